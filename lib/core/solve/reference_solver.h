#pragma once
// The paper's Algorithm 1 (Huang et al. 2017; docs/theory.md §4), kept simple and
// obviously correct as the yardstick for every faster method:
//   1. find a feasible distribution p0 of the class (exact LP, CGAL);
//   2. find its rotation centre omega0: the root of sum p0_i g_i(omega);
//   3. bisect between omega0 and 0 for the end on zero's side, and double
//      omega0 until infeasible then bisect for the other end;
// each candidate omega tested by "is (c, 0) in conv{(x_i, g_i(omega))}"
// (CGAL 3-D hull; exact LP when the hull is flat) for class C and Peshkin,
// and by exact LP feasibility for class K_f.
//   4. where the COR-inside rule splits the feasible set (cor_breakpoints.h),
//      extend each end to the outermost piece by one-sided bisection
//      ("m_max >= 0": (c,0) in hull with (c,-1) added; LP with >= row).
// Each returned end is the infeasible side of its final bracket, so the
// returned interval contains the true one (up to the hull/LP predicates)
// WHERE m_min and m_max are monotone on each COR piece.
//
// The hole in Algorithm 1 (docs/theory.md §4.3): where the rotation centre
// lies inside the region and the optimum puts mass on the COR columns, the
// moment functions are not monotone even between breakpoints, and the
// feasible set can have pieces beyond the first sign change, which the
// bisections never visit. Example: the 90 mm square (MIT rect1), 4 mm grid,
// press-pull CoP at weight 0.99 toward the contact (-0.009, -0.045), exact
// class, rho = 0.14: Algorithm 1 stops at omega_lo = -291.9 rad/m; omega is
// feasible on about [-429.8, -400] too. So, by default (ReferenceOptions::
// cover), each end is then handed to the covering proof of omega_cover.h,
// which proves the range beyond it infeasible or moves the end outwards;
// cover = false runs the paper's algorithm as published.
// Thread-safe: no shared state.

#include "solve/bound_result.h"
#include "mechanics/support_set.h"

namespace pullbounds::solve {

struct ReferenceOptions {
  double tolerance = 1e-7;  // bisection bracket width, rad/m (the paper's)
  int max_doublings = 60;
  // Prove each end outermost (omega_cover.h); false: Algorithm 1 alone.
  bool cover = true;
  int cover_max_lps = 20000;  // per end; beyond it the end is the bracket end (BoundResult::proven = false)
};

BoundResult solve_reference(const mechanics::SupportSet& set, double rho,
                            const ReferenceOptions& options = {});

}  // namespace pullbounds::solve
