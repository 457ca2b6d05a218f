#include "solve/solve_bound.h"

#include "solve/fast_solver.h"
#include "solve/reference_solver.h"

#include <algorithm>

namespace pullbounds::solve {

BoundResult solve_bound(const mechanics::SupportSet& set, double rho, SolverMethod method,
                        double tolerance) {
  if (method == SolverMethod::Reference) {
    ReferenceOptions o;
    o.tolerance = std::max(tolerance, o.tolerance);
    return solve_reference(set, rho, o);
  }
  FastOptions o;
  o.tolerance = tolerance;
  FastSolver solver(o);
  return solver.solve(set, rho);
}

}  // namespace pullbounds::solve
