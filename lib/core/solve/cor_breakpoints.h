#pragma once
// Where the COR-inside rule (docs/theory.md §3) switches on or off along omega.
//
// The rotation centre (x_r, 0), x_r = -1/omega, runs along the contact
// frame's x-axis as omega varies. While it is inside the COR region two extra
// support points exist, so m_min and m_max are non-increasing only *between*
// the omegas at which the COR crosses the region's boundary: when the COR
// enters, m_max jumps up (and m_min down when it leaves). On a coarse grid
// the jump is real in the discrete model: the region near the COR holds no
// grid point, the COR point restores the continuum value there. Hence both
// solvers find each end as the outermost root over the monotone pieces, and
// the returned interval is the hull of the (possibly split) feasible set.

#include "solve/frame_problem.h"

#include <vector>

namespace pullbounds::solve {

// Unscaled omegas in the open interval (lo, hi), increasing.
std::vector<double> cor_breakpoints(const FrameProblem& fp, double lo, double hi);

}  // namespace pullbounds::solve
