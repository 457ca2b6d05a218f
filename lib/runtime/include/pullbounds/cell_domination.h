#pragma once
/// \file
/// Does a fitted bound curve dominate the certified cells (docs/theory.md §6, §9)?
/// Proven on whole intervals, not sampled:
///
/// The cells of a table are intervals J_c = [rho_c, rho_c+1] with certificates
/// cert_c(rho) = k0 + k1 sin(rho) (omega_hi <= cert on J_c for the upper
/// bound, omega_lo >= cert for the lower). The fit f dominates on J_c when
/// h = f - cert >= 0 (upper) or h = cert - f >= 0 (lower) on all of J_c.
///
/// Curvature: for f = a0 + sum_k (a_k cos k rho + b_k sin k rho)
///   + z |sin(rho/2)| + p |cos(rho/2)|, on an interval containing no multiple of
/// 2 pi (for z) or odd multiple of pi (for p) in its interior,
///   |f''| <= M2 = sum_k k^2 (|a_k| + |b_k|) + (|z| + |p|) / 4,
/// because |(|sin(rho/2)|)''| = |sin(rho/2)| / 4 <= 1/4, likewise cos; hence
/// |h''| <= M2 + |k1|. Cells have the kinks (rho = 0, +-pi) at their ends only
/// (checked: an interval with a kink inside is refused).
///
/// On [s, t] of width w with h, h' known at the ends (one-sided at the ends),
///   h >= min(h(s), h(t)) - M2 w^2 / 8            (linear interpolation error)
///   h >= min(h(s), h(s) + h'(s+) w - M2 w^2 / 2)  (Taylor from s: the bound is
///   h >= min(h(t), h(t) - h'(t-) w - M2 w^2 / 2)   concave, so its min is at an end)
/// and the largest of the three is a lower bound of h on [s, t]. The check
/// bisects an interval until that bound is >= -slack, down to max_depth
/// halvings; a leaf still below is a failure (reported with where and by how
/// much). The Taylor forms are what proves h >= 0 next to rho = 0, where
/// h(0) = 0 and only the slope keeps h positive.
///
/// Pure functions: thread-safe.

#include "pullbounds/bound_side.h"
#include "pullbounds/cell_set.h"
#include "pullbounds/fourier.h"

#include <cstdint>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {


/// M2 above.
double series_curvature_bound(const FourierSeries& f);

struct DominationFailure {
  double rho_lo = 0, rho_hi = 0;  ///< the leaf interval that could not be proven
  double deficit = 0;             ///< how far below -slack its lower bound is, rad/m
};

struct DominationReport {
  bool ok = true;
  double min_margin = 0;  ///< smallest proven lower bound of h over all cells, rad/m (>= -slack when ok)
  long intervals = 0;     ///< intervals examined
  std::vector<DominationFailure> failures;  ///< at most max_failures
};

struct DominationOptions {
  double slack = 0.0;  ///< rad/m allowed below zero (round-off)
  int max_depth = 24;  ///< bisections per cell
  int max_failures = 64;
};

/// f against the certificates of `side` of every certified cell (cells of
/// another status are skipped: no claim is made there). Throws
/// std::invalid_argument when the cells are inconsistent
/// (CellSet::shape_error), a cell is empty or holds a kink.
DominationReport check_domination(const FourierSeries& f, BoundSide side, const CellSet& cells,
                                  const DominationOptions& options = {});

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
