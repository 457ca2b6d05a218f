#pragma once
// The union of two sets of certified cells (pullbounds/cell_domination.h) as
// one set on the safe side of both: what a conservative fit must dominate
// when it has to hold for the discrete support points (the inner cells, docs/theory.md
// §9) and for the continuous object (the outer cells, docs/theory.md §10) at once
// (fit.dominate = outer).
//
// The grids may differ; both must span the same [rho_0, rho_end]. On each
// interval [x, y] of the merged grid (the union of both grids' nodes), with
// s = sin(rho) in [s_lo, s_hi] there (the end values, widened to -1 or 1 when
// -pi/2 or pi/2 lies inside), the upper certificates k0 + k1 s of both sets
// are lines in s; their max is convex in s, so the chord through
// (s_lo, max at s_lo) and (s_hi, max at s_hi) lies above both on the whole
// range and hence at every rho of [x, y]. The lower side takes the chord of
// the min (concave). A line at s = 0 through 0 stays so (cells at rho = 0 and
// pi keep vanishing there). The chord's coefficients are nudged outwards by
// whole ulps until its end values are >= (upper) the max in floating point.
// Where only one set certifies an interval (status 0), its line is taken as
// it is; where neither does, the interval keeps the first set's status.
// Pure function: thread-safe.

#include "pullbounds/cell_set.h"

namespace pullbounds::fit {

// The kind of a united cell is Affine where a chord was taken, else that of
// the set whose line it keeps. Throws std::invalid_argument when a set is
// empty or inconsistent (CellSet::shape_error, a grid that does not increase)
// or the spans differ.
CellSet unite_cells(const CellSet& a, const CellSet& b);

}  // namespace pullbounds::fit
