#pragma once
/// \file
/// The certified bound a table gives at every rho (docs/theory.md §5, §9): the tighter of
/// the conservative fit and a continuous envelope of the certified cells.
///
/// Cells (table.h, BoundCurves): on cell c = [r_c, r_c+1] the table proves
/// omega_hi(rho) <= u_c(rho) = k0_c + k1_c sin(rho) (upper; lower mirrored).
/// The cells alone are a staircase of such pieces, discontinuous at the
/// nodes; a bound ODE's comparison argument (propagation.h) wants a
/// continuous right-hand side. The envelope E closes the gaps:
///
///   V_j = max(u_c-1(r_j), u_c(r_j))            (the stricter side at node j)
///   E(rho) = u_c(rho) + (V_c - u_c(r_c)) (r_c+1 - rho) / w_c
///                     + (V_c+1 - u_c(r_c+1)) (rho - r_c) / w_c,   rho in cell c.
///
/// Both ramps are >= 0 on the cell (V_j >= u_c at its own nodes), so
/// E >= u_c >= omega_hi on every cell: E is an upper bound at EVERY rho; and
/// E(r_j) = V_j from both sides, so E is continuous (Lipschitz: |k1| plus the
/// ramp slopes). The grid spans [-pi, pi] (checked) and the end nodes share
/// V = max of the two end cells, so E is continuous across the wrap too; rho
/// outside is wrapped by 2 pi. Lower mirrors everything (min, ramps <= 0).
///
/// Round-off: E is evaluated in double precision and then moved to the safe
/// side by 1e-12 (1 + M) plus S 8 eps (1 + |rho|) (M the largest sum of a
/// cell's |coefficients|, one allowance for the whole curve so that E stays
/// continuous; S the envelope's largest slope: the wrap of rho and the cell
/// lookup may be off by a few ulps of rho).
///
/// Tables whose fits dominate the outer cells (dominates = "outer") bound the
/// continuous object's class as well: there the cell bound is the larger
/// (upper) of the inner and the outer envelope, the union of both classes,
/// which is what the fit was proven against.
///
/// CertifiedCurve = min(fit, cell bound) for an upper bound, max for a lower
/// one: both are valid bounds, so their min is one too, continuous, and never
/// looser than either. Near the equilibrium the cells are typically within
/// 1% of the sampled curve while a one-sided Fourier series of order <= 30
/// that follows the curve's steps elsewhere is 5-25% above it (docs/bounds.md).
/// A cell set with any cell not certified (status != 0) gives no envelope
/// (the fit alone is used); an empty class has no curve at all.
/// Evaluation: O(1) bucket lookup plus one sin; thread-safe after construction.

#include "pullbounds/table.h"
#include "pullbounds/cell_set.h"
#include "pullbounds/tabulated_curve.h"
#include "pullbounds/node_grid.h"

#include <algorithm>
#include <cstdint>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

class CellEnvelope {
 public:
  using Side = TabulatedCurve::Side;
  CellEnvelope() = default;  ///< empty(): no envelope
  /// The certificates of `side` of `cells` (pullbounds/cell_set.h), whose
  /// grid must be strictly increasing and span [-pi, pi] within 1e-9. Throws
  /// std::invalid_argument for a malformed set; a set with an uncertified cell
  /// gives an empty envelope.
  CellEnvelope(const CellSet& cells, Side side);

  bool empty() const { return rho_.empty(); }
  /// The envelope at rho (any real: wrapped), moved to the safe side by its
  /// round-off allowance. Must not be called on an empty envelope.
  double value(double rho) const;
  double max_slope() const { return slope_; }  // S, rad/m per rad
  const std::vector<double>& grid() const { return rho_; }  // the cell nodes
  /// |k1| of the cell holding rho (wrapped): E'' = -k1 sin(rho) there.
  double curvature_at(double rho) const;

 private:
  size_t cell_of(double rho) const;  ///< rho in [rho_.front(), rho_.back()]
  Side side_ = Side::Upper;
  std::vector<double> rho_;
  std::vector<double> coef_;    ///< 4 per cell: k0, k1, ramp at the left node, ramp at the right node
  detail::NodeBuckets buckets_;
  double slope_ = 0;
  double magnitude_ = 0;  ///< largest |k0| + |k1| + |ramps| of a cell: the round-off scale
};

/// The envelopes a curve's fit was proven against: the inner cells', and the
/// outer cells' too for dominate: outer; both empty when the fit alone must
/// serve (no cells, an uncertified cell, or no outer envelope for an outer
/// table: the inner one alone does not bound the continuous object). Throws
/// std::invalid_argument for malformed cells.
struct CellEnvelopes {
  CellEnvelope inner, outer;
};
CellEnvelopes proven_envelopes(const BoundCurves& curves, CellEnvelope::Side side);

class CertifiedCurve {
 public:
  using Side = TabulatedCurve::Side;
  CertifiedCurve() = default;
  /// The fit of `side` tabulated (tabulated_curve.h, `cells`), and the
  /// envelope of the cells the fit was proven against. Throws
  /// std::invalid_argument for an empty class or malformed cells.
  CertifiedCurve(const BoundCurves& curves, Side side, int cells = 4096);
  /// The cell envelopes in use (empty when the fit alone is used).
  const CellEnvelope& inner() const { return inner_; }
  const CellEnvelope& outer() const { return outer_; }

  double value(double rho) const {
    const double f = fit_.value(rho);
    if (inner_.empty()) return f;
    double e = inner_.value(rho);
    if (!outer_.empty()) e = side_ == Side::Upper ? std::max(e, outer_.value(rho)) : std::min(e, outer_.value(rho));
    return side_ == Side::Upper ? std::min(f, e) : std::max(f, e);
  }
  bool uses_cells() const { return !inner_.empty(); }
  const TabulatedCurve& fit() const { return fit_; }

 private:
  Side side_ = Side::Upper;
  TabulatedCurve fit_;
  CellEnvelope inner_, outer_;
};

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
