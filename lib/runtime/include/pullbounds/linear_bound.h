#pragma once
/// \file
/// A continuous piecewise-linear bound on a table's rates, and the EXACT flow
/// of the bound ODE it defines (docs/theory.md §5), for propagating certified curves.
///
/// Why: the certified curves (cell_envelope.h) are kinked at every cell node,
/// and a Runge-Kutta method's error estimate does not see kinks. A function
/// linear in rho between nodes has a closed-form flow instead:
///   rho' = p + q (rho - r), rho(0) = r   =>   rho(s) = r + p expm1(q s) / q
/// (r + p s when q = 0), and the distance to reach the piece's end e is
/// log(P(e) / p) / q (same sign; (e - r) / p when q = 0). The solution of a
/// scalar autonomous ODE is monotone and never crosses a zero of P, so the
/// flow walks from piece to piece in one direction and stops inside the piece
/// where P changes sign (approaching its zero) or where the length runs out.
///
/// The bound (upper; lower mirrored with min and margins subtracted):
///   nodes: the union of a uniform grid of `grid` cells over [-pi, pi] (0 and
///   +-pi are nodes, where the fits' kink terms break) and every node of the
///   cell sets used (cell_envelope.h), so that on each interval c = [a, b]
///   both the fit f and the cell envelope E are smooth;
///   per interval two valid lines: the fit's chord lifted by M2 w^2 / 8
///   (M2 >= |f''|: series_curvature_bound, cell_domination.h) and the
///   envelope's chord lifted by |k1| w^2 / 8 (E = k0 + k1 sin + linear there;
///   for dominate: outer, the line through the larger of the inner and outer
///   lifted chords at both ends, which is above both); each is >= the true
///   bound on the interval (chord error of a C2 function), so either serves:
///   L_c is the lower of the two (by the sum at the ends);
///   V_j = max(L_c-1(x_j), L_c(x_j)), and P is the linear interpolant of V.
/// On interval c, P is the line through (V_c, V_c+1) >= L_c >= the bound, so
/// P bounds the class at every rho; it is continuous (and 2 pi periodic:
/// V_0 = V_n), so the comparison argument holds for rho' = P(rho).
/// Round-off: every line is lifted by 1e-12 (1 + |coefficients|); each flow
/// result is moved to the safe side (up for an upper bound) by 1e-12 (1 +
/// |rho|), which covers the few ulps that each piece's log and expm1 and the
/// shift of rho by the heading can lose.
/// Thread-safe after construction (pure).

#include "pullbounds/bound_side.h"
#include "pullbounds/node_grid.h"
#include "pullbounds/table.h"

#include <cstdint>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

class LinearBound {
 public:
  using Side = BoundSide;  ///< pullbounds/bound_side.h
  LinearBound() = default;
  /// Throws EmptyClassError for an empty class; std::invalid_argument for
  /// malformed cells or a grid that is not a power of two in 16..2^20.
  /// Without certified cells (or with one not certified) the fit alone is used.
  LinearBound(const BoundCurves& curves, Side side, int grid = 4096);

  double value(double rho) const;  ///< P(rho), rad/m; any real rho (wrapped)
  /// The exact flow of rho' = P(rho) over `length` metres (>= 0) from rho
  /// (unwrapped: the result is on the same branch), moved to the safe side.
  /// *pieces (if given) is incremented by the pieces traversed.
  double advance(double rho, double length, long* pieces = nullptr) const;
  const std::vector<double>& grid() const { return x_; }  // the nodes, -pi .. pi
  bool uses_cells() const { return uses_cells_; }

 private:
  size_t piece_of(double r, bool forward) const;  ///< r in [x_0, x_n]
  Side side_ = Side::Upper;
  bool uses_cells_ = false;
  std::vector<double> x_, v_;  ///< nodes (x_0 = -pi, x_n = pi) and P there
  std::vector<double> cross_;  ///< distance to cross piece c where P keeps its sign there, else -1
  detail::NodeBuckets buckets_;
};

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
