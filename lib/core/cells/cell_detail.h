#pragma once
// Constants shared by the cell solver's parts (cells/cor_arc, node_problem,
// node_root, cell_solver.cpp); internal to lib/core/cells.

#include "geometry/polygon.h"
#include "mechanics/sin_range.h"

#include <limits>

namespace pullbounds::solve::cells_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Round-off allowance added to every lifted moment (scaled units, ~1 m / L).
inline constexpr double kCellRoundoff = 1e-12;
// A cell whose closure comes this close (in |sin rho|) to a zero of sin is a sine cell.
inline constexpr double kSineCellThreshold = 1e-9;
// Sine cells need (2/d) S r_max below this (monotone relaxed moments, docs/theory.md §9 note in the header).
inline constexpr double kSineCellMaxSpeed = 0.5;
// Lift passes per node end, and the shrink of the omega range that earns another pass.
inline constexpr int kLiftPasses = 4;
inline constexpr double kLiftPassShrink = 0.5;
// A node's first pass covers the range beyond this many times the previous
// node root's excess over its point value (cell_solver.cpp, solve_node).
inline constexpr double kExcessGuess = 1.3;
// Refinement target: this share of the largest |sin| the sine-cell conditions allow.
inline constexpr double kSineRefineShare = 0.9;
// First Newton iterate of a node root: this share of the piece inside its inner end.
inline constexpr double kGuessShare = 1e-6;
// Number of COR columns reserved: two moments (+-|x_r|) at up to three positions.
inline constexpr int kCorColumns = 6;
// The interval relaxation's COR columns (NodeProblem::relaxation): those of
// both ends of the omega interval.
inline constexpr int kCoverColumns = 2 * kCorColumns;
// Angles (rad) within this of an arc's ends count as on the arc (CorArc).
inline constexpr double kArcAngleSlack = 1e-12;
// A piece counts as touching an omega interval within this share of |omega|
// (the pieces' ends are rounded; the covering includes the COR columns then).
inline constexpr double kPieceMargin = 1e-12;

using geometry::Vec2;

using mechanics::sin_range;

}  // namespace pullbounds::solve::cells_detail
