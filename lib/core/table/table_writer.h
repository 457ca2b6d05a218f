#pragma once
// The fit + write stage: Fourier fits for every (object, contact, class,
// bound) of a complete sweep, then the versioned table (tables/SCHEMA.md),
// written atomically. Fits run in parallel (OpenMP); each writes its own slot,
// so the table is bit-identical at any thread count.
//
// Fails (throws std::runtime_error naming object/contact/class/bound) when a
// conservative fit is unsafe on the check grid after widening.

#include "config/config.h"
#include "model/object_model.h"
#include "sweep/sweep.h"

#include <string>
#include <vector>

namespace pullbounds::table {

struct TableSummary {
  int curves = 0;
  int infeasible_curves = 0;        // (contact, class) pairs whose class is empty, x2 bounds
  int over_tolerance = 0;           // fits whose check error exceeds fit.tolerance at max_order
  double worst_error_check = 0.0;   // rad/m
  int max_order_used = 0;
};

// `progress` (optional) is called from one thread at a time with (tasks
// fitted, tasks).
TableSummary write_table(const config::Config& config, const std::vector<model::ObjectModel>& models,
                         const sweep::SweepResult& sweep, const std::string& path, int threads,
                         const sweep::Progress& progress = {});

}  // namespace pullbounds::table
