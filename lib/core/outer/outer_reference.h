#pragma once
// The independent, slower path for the outer bounds of the continuous object
// (docs/theory.md §10; fast path: outer_solver.h). The relaxation is the same (its
// columns come from OuterSolver::relaxation, whose moment bounds are checked
// against g itself by the tests); what is independent is everything the fast
// path adds on top: the LP is solved exactly by CGAL in its plain primal form
//
//   max (min, for the lower end) sum_k w_k V_k   s.t.  w >= 0, sum w = 1,
//   sum w_k y_k = c,  sum_{k in group g} w_k <= cap_g,
//
// instead of by the dual certificate over a warm-started restricted simplex,
// and each end is found by plain bisection on the sign of that exact optimum
// (expanding outwards from the start by 4x steps) instead of Illinois steps.
// The LP goes through solve_exact_lp (exact_lp.h). Thread-safe: no shared state.

#include "outer/outer_solver.h"

#include <optional>

namespace pullbounds::solve {

// The exact optimum of the relaxation of `side` at end a (end_b = false) or b, metres;
// nullopt when the relaxation is infeasible (the continuum class is empty).
std::optional<double> outer_relaxed_optimum(const OuterSolver::Relaxation& relaxation, BoundSide side, bool end_b);

struct OuterReferenceOptions {
  double tolerance = 1e-5;  // rad/m, bisection bracket width
  int max_expansions = 40;
  int max_bisections = 200;
  OuterOptions relaxation;  // refinement options (tolerance unused)
};

OuterResult solve_outer_reference(const mechanics::OuterSet& set, double rho_a, double rho_b, double lo_start,
                                  double hi_start, const OuterReferenceOptions& options = {});

}  // namespace pullbounds::solve
