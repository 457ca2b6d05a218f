#include "solve/solve_bound.h"

#include "solve/reference_solver.h"

#include <algorithm>

namespace pullbounds::solve {

BoundSolver::BoundSolver(SolverMethod method, double tolerance)
    : method_(method), tolerance_(tolerance), fast_(FastOptions{tolerance}) {}

BoundResult BoundSolver::solve(const mechanics::SupportSet& set, double rho) {
  if (method_ == SolverMethod::Reference) {
    ReferenceOptions o;
    o.tolerance = std::max(tolerance_, o.tolerance);
    return solve_reference(set, rho, o);
  }
  return fast_.solve(set, rho);
}

BoundResult solve_bound(const mechanics::SupportSet& set, double rho, SolverMethod method, double tolerance) {
  BoundSolver solver(method, tolerance);
  return solver.solve(set, rho);
}

}  // namespace pullbounds::solve
