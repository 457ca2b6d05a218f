#pragma once
// A certified table for an online Object, written by the pipeline itself.
//
// save_table() writes the config a user would have written for this object
// (one outline polygon, its grid spacing, CoP rule and Peshkin disc, the
// contacts as body-frame points, the classes, the rho samples and the fit
// options), then runs the same stages as `pullbounds-sweep` and
// `pullbounds-fit` on it in this process: the sweep's point solves and
// certified cells, the conservative fits proven against them, and the
// versioned table (tables/SCHEMA.md), written atomically. The table embeds
// that config, so `pullbounds-verify --recompute` re-derives it like any
// other, and every loader checks it the same way.
//
// Rules: as a config's (configs/README.md) and the Object's own; an Object
// of several polygons cannot be written (a config object has one outline):
// std::invalid_argument naming the rule. A fit that cannot be proven is a
// std::runtime_error and nothing is written.

#include "online/online_object.h"
#include "table/table_writer.h"

#include <string>
#include <vector>

namespace pullbounds::online {

struct SaveTableRequest {
  std::string name = "object";  // the object's and the table's name
  size_t samples = 201;         // rho samples on [-pi, pi] (config rho.count), odd >= 5
  int check_factor = 4;         // fit.check_factor (1..16)
  double fit_tolerance = 0.02;  // fit.tolerance, rad/m
  int max_order = 30;           // fit.max_order
  double tolerance = 1e-10;     // solver.tolerance, rad/m
  int threads = 0;              // 0: all cores
};

// The config text save_table() runs (YAML; every number printed to round
// trip exactly). Throws std::invalid_argument on a broken rule.
std::string table_config(const Object& object, const std::vector<Vec2>& contacts,
                         const std::vector<mechanics::BoundClass>& classes, const SaveTableRequest& request);

fit::FitSummary save_table(const Object& object, const std::string& path, const std::vector<Vec2>& contacts,
                               const std::vector<mechanics::BoundClass>& classes, const SaveTableRequest& request);

}  // namespace pullbounds::online
