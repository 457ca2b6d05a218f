#pragma once
// A configured object made ready to solve: its discretised support and, per
// (contact, class), the SupportSet a solver takes.

#include "config/config.h"
#include "mechanics/support_set.h"

#include <vector>

namespace pullbounds::model {

struct ObjectModel {
  config::ObjectSpec spec;  // its own copy: a model outlives the Config it came from
  std::vector<geometry::Vec2> support;  // body frame, docs/theory.md §3 discretisation

  mechanics::SupportSet support_set(size_t contact, const mechanics::BoundClass& bound_class) const;
};

ObjectModel build_model(const config::ObjectSpec& spec);
std::vector<ObjectModel> build_models(const config::Config& config);

}  // namespace pullbounds::model
