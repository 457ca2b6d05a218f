#pragma once
// Certified cells over a grid whose nodes are point-solved already (docs/theory.md
// §9): what a sweep task and the online API's certify option compute.
//
// The grid is refined next to rho = 0 and +-pi (refine_for_sine_cells) so
// that the cells touching a zero of sin can vanish there; the point values at
// the nodes the grids share are the caller's, the added nodes get a fresh
// FastSolver solve (in grid order: deterministic); certify_cells then proves
// one cell per interval, refining where a cell is loose (cell_solver.h).
// Thread-safe (no shared state).

#include "cells/cell_solver.h"
#include "mechanics/support_set.h"
#include "pullbounds/cell_set.h"

#include <vector>

namespace pullbounds::cells {

// The cells' root tolerance (rad/m) when the point solves' is finer: every
// node root, sine root and covering is returned on its outer side, so a
// coarser tolerance loosens a cell by at most this much and never breaks it.
// Against the cells' excess over the curve (medians 2e-3 to 8e-3 rad/m on the
// MIT table) 1e-6 is invisible, and it saves the last Newton and covering
// rounds of every node (a tenth of a certified sweep).
inline constexpr double kCellRootTolerance = 1e-6;

struct GridCertificate {
  CellSet cells;            // on the refined grid; failed cells carry zero coefficients
  long evaluations = 0;     // LP solves of the cells
  long cover_lps = 0;       // of which the node roots' coverings (solve/omega_cover.h)
  long unproven = 0;        // node roots whose covering hit its work limit (valid, loose)
};

// The point solves' values on `rho` (one per node, rad/m; values where the
// status is not Ok are ignored). rho strictly increasing, steps < pi/2.
// `tolerance` (rad/m) is the point solves'; the cells use
// max(tolerance, kCellRootTolerance).
GridCertificate certify_grid(const mechanics::SupportSet& set, const std::vector<double>& rho,
                             const std::vector<double>& omega_lo, const std::vector<double>& omega_hi,
                             const std::vector<BoundStatus>& status, double tolerance);

}  // namespace pullbounds::cells
