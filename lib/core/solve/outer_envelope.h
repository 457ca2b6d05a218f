#pragma once
// The outer envelope of a bound curve over a rho grid: per cell J_c =
// [rho_c, rho_c+1] the interval [lower_c, upper_c] that contains the
// continuous object's feasible set at every rho of J_c (OuterSolver over the
// cell, SPEC 9 + 10). What a table stores beside the inner samples and cells.
// Searches start at the inner values of the cell's two nodes (when Ok).
// Deterministic; one OuterSolver per call, so thread-safe per call.

#include "mechanics/outer_cells.h"
#include "solve/bound_result.h"
#include "solve/outer_solver.h"

#include <vector>

namespace pullbounds::solve {

struct OuterEnvelope {
  std::vector<double> lower, upper;  // rad/m, one per cell (rho.size() - 1)
  std::vector<BoundStatus> status;
  long evaluations = 0;
  std::string message;  // first failure
};

// rho strictly increasing with steps < pi/2; inner_lo / inner_hi / inner_status
// per node (the sweep's point solves), used only as starting points.
OuterEnvelope outer_envelope(const mechanics::OuterSet& set, const std::vector<double>& rho,
                             const std::vector<double>& inner_lo, const std::vector<double>& inner_hi,
                             const std::vector<BoundStatus>& inner_status, const OuterOptions& options = {});

}  // namespace pullbounds::solve
