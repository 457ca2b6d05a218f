#pragma once
// A lower bound on a ThreeRowSimplex problem's optimum from any duals, by
// weak duality: no LP solve, one pass over the columns.
//
// The problem (three_row_simplex.h):
//   minimise c.p  subject to  sum_j p_j = b0,  |sum_j x_j p_j - b1| <= r1,
//   |sum_j y_j p_j - b2| <= r2,  0 <= p_j <= u_j  (u_j may be +inf).
// For any pi = (pi0, pi1, pi2) and any feasible p, with d_j = c_j - pi.a_j,
// a_j = (1, x_j, y_j):
//   c.p = pi.(A p) + sum_j d_j p_j
//       >= pi0 b0 + sum_{k=1,2} (pi_k b_k - |pi_k| r_k) + sum_j min(0, d_j) u_j,
// since pi_k (A p)_k >= pi_k b_k - |pi_k| r_k on the ranged rows and
// d_j p_j >= min(0, d_j) u_j on the box. A column with u_j = +inf would make
// the sum -inf when d_j < 0, so pi0 is first lowered by the most negative
// such d_j (less a rounding allowance), which makes every uncapped d_j >= 0
// and keeps the bound finite.
//
// Rounding: with round-to-nearest, each term u_j min(0, d_j) is computed with
// at most 6 roundings, and a sum of m terms adds at most (m - 1) more, so the
// computed value differs from the exact one by at most gamma_{m+8} T, T the
// sum of the absolute values of everything summed and of each d_j's
// operands (Higham, Accuracy and Stability, 2.2 and 3.1). `margin` is
// 2 (m + 8) 2^-53 T >= that: `value > margin` proves the exact optimum of
// the problem with these (computed) costs is > 0.
// Where it is used: FastSolver proves a COR-piece scan's sign with the duals
// of a nearby solve instead of solving a cold LP (fast_solver.h).
// Columns::caps == Boxed skips the search for uncapped columns (and repeats
// the pass with Check if one turns up); every other hint is ignored.
// Pure function: thread-safe.

#include "lp/three_row_simplex.h"

#include <Eigen/Core>

namespace pullbounds::solve {

struct WeakDualBound {
  double value = 0.0;   // D(pi), as computed
  double margin = 0.0;  // bound on |computed - exact D(pi)|
  double pi0 = 0.0;     // the pi0 of D: pi[0], lowered when uncapped columns need it
  // Whether the bound proves the optimum is > 0 (or the problem infeasible).
  bool proves_positive() const { return value > margin; }
};

// columns: n real columns (the caller's, without artificials or slacks);
// cost of length n; b the right-hand side; pi any finite duals. A column
// with u_j <= 0 (or NaN) is fixed at 0 and contributes nothing.
WeakDualBound weak_dual_bound(const ThreeRowSimplex::Columns& columns, const double* cost, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& pi);

}  // namespace pullbounds::solve
