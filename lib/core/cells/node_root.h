#pragma once
// A node's outermost root over its pieces, and the affine majorant of a
// cell's proven staircase (cells/cell_solver.h). Internal to lib/core/cells.

#include "cells/node_problem.h"

#include <limits>
#include <vector>

namespace pullbounds::solve::cells_detail {

// The tightest line y = q0 + q1 sin(rho) (smallest value at the cell's
// midpoint, not above `cap` at either end) above the staircase that the
// levels prove on the cell [ra, rb].
// With t = (rho - ra) / (rb - ra) and the levels ascending: level k proves
// y(rho_t) <= y_k wherever (1 - t) A_k + t B_k < 0 (A_k, B_k the
// sign-oriented lifted end values at y_k, with lifts for [y_k, y_k+1] only)
// AND every level above it holds at t (the chain: together they cover
// [y_k, ymax]); ymax holds everywhere. Each level's t-set is an interval
// (linear condition, intersected with the next level's), shrunk by
// kAffineShrink so that round-off in its end cannot enlarge it; the staircase is constant between the sets' ends, and since sin
// is monotone on the cell (the caller checks), a line that is above each
// step's value at both ends of the step is above it on the whole step.
struct AffineBound {
  bool ok = false;
  double q0 = 0.0, q1 = 0.0;
};

inline constexpr double kAffineShrink = 1e-9;

// The t-set of one level on its own: where (1 - t) a + t b < 0 on [0, 1],
// shrunk by kAffineShrink at an end inside the cell; empty when lo > hi.
struct LevelRange {
  double lo, hi;
  bool empty() const { return lo > hi; }
};
LevelRange level_range(double a, double b);


struct NodeRoot {
  BoundStatus status = BoundStatus::Ok;
  double hi = 0, lo = 0;  // unscaled rad/m
  std::string message;
};

AffineBound affine_majorant(double ra, double rb, const std::vector<double>& y, const std::vector<double>& A,
                            const std::vector<double>& B, double ymax, double cap);

// The outermost root over the pieces clipped to [lo, hi] (scan from the far
// end; see the header). No sign change in the range: the relaxed problem
// is infeasible on all of it, and the inner end (lo for Upper, hi for Lower)
// is returned, which is then a valid bound.
// `hint` (scaled omega; NaN: none): where the root is expected. Newton starts
// there when it lies inside the piece holding the root, else just inside the
// piece's inner end; where it starts decides only the cost (monotone_root.h).
RootOutcome outermost_root(NodeProblem& prob, ThreeRowSimplex& lp, NodeProblem::Side side,
                           const std::vector<Piece>& all, double lo, double hi, const RootSearch& search,
                           int& evals, double hint = std::numeric_limits<double>::quiet_NaN());

}  // namespace pullbounds::solve::cells_detail
