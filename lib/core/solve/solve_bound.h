#pragma once
// One-off bound computation with either solver (the query stage's entry point).
// Thread-safe: each call builds its own solver state.

#include "config/config.h"
#include "mechanics/support_set.h"
#include "solve/bound_result.h"

namespace pullbounds::solve {

// `tolerance` is the fast solver's per-end tolerance; the reference solver
// uses max(tolerance, its own 1e-7 default) since bisection to 1e-10 is slow.
BoundResult solve_bound(const mechanics::SupportSet& set, double rho, SolverMethod method,
                        double tolerance);

}  // namespace pullbounds::solve
