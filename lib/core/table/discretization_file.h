#pragma once
// The discretize stage's output: provenance plus every object's geometry
// group (tables/SCHEMA.md, format "pullbounds-discretization"), written
// atomically.

#include "config/config.h"
#include "model/object_model.h"

#include <string>
#include <vector>

namespace pullbounds::table {

void write_discretization(const config::Config& config, const std::vector<model::ObjectModel>& models,
                          const std::string& path);

}  // namespace pullbounds::table
