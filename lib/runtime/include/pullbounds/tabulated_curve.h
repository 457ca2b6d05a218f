#pragma once
/// \file
/// A fitted bound curve resampled for speed: piecewise cubic Hermite on a
/// uniform grid of n cells over [-pi, pi) (nodes at rho = -pi + j h,
/// h = 2 pi / n, n a power of two so that rho = 0 and rho = +-pi are nodes and
/// the kinks of the series fall on nodes, with one-sided slopes there).
///
/// Conservative by construction: on each cell the Hermite error is at most
/// h^4 / 384 max |f''''| (the cubic Hermite remainder), and for the series
///   max |f''''| <= M4 = sum_k k^4 (|a_k| + |b_k|) + (|kink_zero| + |kink_pi|) / 16,
/// so the table is shifted by E = h^4 M4 / 384 plus a rounding allowance to
/// the safe side: upward for an upper bound (value >= alpha_hat >= alpha),
/// downward for a lower bound. E is reported (margin()); at n = 4096 it is
/// around 1e-8 rad/m for the shipped tables. Evaluation is O(1) (a few ns);
/// the derivative is that of the interpolant (consistent with its values).
/// Thread-safe after construction.

#include "pullbounds/bound_side.h"
#include "pullbounds/angles.h"
#include "pullbounds/fourier.h"

#include <cmath>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

class TabulatedCurve {
 public:
  using Side = BoundSide;  ///< pullbounds/bound_side.h
  TabulatedCurve() = default;
  TabulatedCurve(const FourierSeries& series, Side side, int cells = 4096);

  double value(double rho) const {
    double d;
    return evaluate(rho, d);
  }
  /// Value, and the derivative in *derivative.
  double evaluate(double rho, double& derivative) const {
    double x = (rho + kPi) * inv_h_;
    // x mod n without a libm call: floor(x / n) from truncation.
    const double q = x * inv_n_;
    long long wraps = static_cast<long long>(q);
    if (static_cast<double>(wraps) > q) --wraps;
    x -= n_ * static_cast<double>(wraps);
    int j = static_cast<int>(x);
    if (j >= n_) j = n_ - 1;  // x == n after rounding
    if (j < 0) j = 0;
    const double t = x - j;
    const double* c = &coeff_[4 * static_cast<size_t>(j)];
    derivative = (c[1] + t * (2.0 * c[2] + 3.0 * t * c[3])) * inv_h_;
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  }
  double margin() const { return margin_; }  // the safety shift E, rad/m
  int cells() const { return n_; }
  bool empty() const { return coeff_.empty(); }

 private:
  int n_ = 0;
  double inv_h_ = 0, inv_n_ = 0, margin_ = 0;
  std::vector<double> coeff_;  ///< 4 per cell: value, h f', and the two cubic terms, in t in [0, 1)
};

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
