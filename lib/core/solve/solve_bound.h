#pragma once
// Bound computation with either solver, the one place that says how a
// SolverMethod and a tolerance become a solve (sweeps, queries, online use).
//
// BoundSolver: for a run of rho on one support set. The fast method keeps its
// warm start between calls (results do not depend on it beyond the LP's
// choice among tied optimal bases; see fast_solver.h), so give each thread
// or task its own. solve_bound: one-off, thread-safe (its own state per call).

#include "mechanics/support_set.h"
#include "solve/bound_result.h"
#include "solve/fast_solver.h"

namespace pullbounds::solve {

class BoundSolver {
 public:
  // `tolerance` is the fast solver's per-end tolerance (rad/m); the reference
  // solver uses max(tolerance, its own 1e-7 default): bisection to 1e-10 is slow.
  BoundSolver(SolverMethod method, double tolerance);
  BoundResult solve(const mechanics::SupportSet& set, double rho);

 private:
  SolverMethod method_;
  double tolerance_;
  FastSolver fast_;
};

BoundResult solve_bound(const mechanics::SupportSet& set, double rho, SolverMethod method, double tolerance);

}  // namespace pullbounds::solve
