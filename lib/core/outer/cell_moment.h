#pragma once
// Bounds on the friction moment g(x; omega) over a small region of the plane
// instead of at a point (docs/theory.md §10: the continuous object). Contact
// frame, fixed omega; any consistent length unit (every bound is homogeneous:
// g and the remainders of degree 1, the gradient of degree 0). Pure
// functions: thread-safe.
//
// Gradient in x (fixed omega). With N = x1 + omega |x|^2, v = (-omega x2,
// 1 + omega x1), g = -N / |v|:
//   grad N = (1 + 2 omega x1, 2 omega x2),  grad |v| = omega (v2, -v1) / |v|,
//   grad g = -grad N / |v| + N omega (v2, -v1) / |v|^3.
//
// Curvature in x. In geometric form (mechanics/moment_curvature.h) g =
// -sgn(omega) h(x), h = x . e, e = (x - P) / |x - P|, P = (x_r, 0) the COR,
// and for every unit u
//   |u^T Hess h u| <= 2 / D + (2 / sqrt 3) r / D^2,      r = |x|, D = |x - P|,
// so on a convex set S with r <= r_max and D >= D_min > 0 (omega = 0: g = -x1
// is linear, the bound is 0), for x, y in S Taylor's theorem gives
//   g(y) <= g(x) + grad g(x) . (y - x) + H |y - x|^2 / 2,
//   g(y) >= g(x) + grad g(x) . (y - x) - H |y - x|^2 / 2,
//   H = 2 / D_min + (2 / sqrt 3) r_max / D_min^2.
// For a square of side s and x its centre, |y - x|^2 <= s^2 / 2: the
// first-order remainder of a square is E = H s^2 / 4.
//
// Zeroth order, valid whether or not the region contains the COR. Writing x =
// P + D e, x . e = x_r e1 + D and -sgn(omega) x_r = |x_r|, so
//   g(x) = |x_r| e1(x) - sgn(omega) D(x),
// and on an axis-aligned box B (in the contact frame)
//   g <= |x_r| max_B e1 - (omega > 0 ? D_min : -D_max),
//   g >= |x_r| min_B e1 - (omega > 0 ? D_max : -D_min),
// together with |g| <= |x| <= r_max(B) (|x . e| <= |x|). max_B e1 = 1 when the
// ray from P in direction +x meets B (min_B e1 = -1 for -x); otherwise the
// angles under which B is seen from P form an interval of width < pi not
// containing 0 (resp. pi), cos is extreme at its ends, and the ends are seen
// through corners of B: the corner values are exact. At the COR itself the
// moment is set-valued in [-|x_r|, |x_r|] (docs/theory.md §3), inside these bounds. The
// excess of the bound over the true extreme is at most D_max - D_min <=
// diam(B) (plus a rounding allowance of a few ulps of |x_r| + D_max + r_max,
// which matters only when |x_r| >> D), whatever |x_r| is: this is the fallback for the tiny cells next to
// the COR where H explodes.

#include "mechanics/moment.h"
#include "mechanics/moment_curvature.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pullbounds::mechanics {

struct MomentGradient {
  double g;        // moment
  double gx, gy;   // d g / d x1, d g / d x2
};

// Value and gradient at a point off the COR (|v| > kCorSpeedEpsilon; callers
// keep first-order cells at a positive distance from the COR).
inline MomentGradient moment_gradient(double x1, double x2, double omega) {
  const double v1 = -omega * x2, v2 = 1.0 + omega * x1;
  const double speed2 = v1 * v1 + v2 * v2;
  const double speed = std::sqrt(speed2);
  const double n = x1 + omega * (x1 * x1 + x2 * x2);
  const double inv = 1.0 / speed, inv3 = inv / speed2;
  return {-(x1 * v2 - x2 * v1) * inv, -(1.0 + 2.0 * omega * x1) * inv + n * omega * v2 * inv3,
          -(2.0 * omega * x2) * inv - n * omega * v1 * inv3};
}

// H above: sup of |u^T Hess g u| over a convex set with |x| <= r_max and
// distance >= d_min from the COR; +inf when d_min <= 0; 0 at omega = 0 (pass
// d_min = +inf).
inline double moment_hessian_bound(double r_max, double d_min) {
  if (!(d_min > 0.0)) return std::numeric_limits<double>::infinity();
  if (std::isinf(d_min)) return 0.0;
  return 2.0 / d_min + kTwoOverSqrt3 * r_max / (d_min * d_min);
}

struct MomentRange {
  double lo, hi;  // lo <= g(x; omega) <= hi for every x in the box (COR included)
};

// The largest |corner| of a box, rounded up: the reach |x| <= r_max of its points.
inline double box_reach(const Box& b) {
  return std::max(std::max(norm_up(b.xlo, b.ylo), norm_up(b.xhi, b.ylo)),
                  std::max(norm_up(b.xhi, b.yhi), norm_up(b.xlo, b.yhi)));
}

// The zeroth-order bounds above on the box B, given its reach r_max =
// box_reach(B) and (omega != 0) its distance d_min =
// box_to_axis_segment_below(B, x_r, x_r) to the COR x_r = rotation_centre(omega)
// (callers that need them anyway pass them in: the outer solver's leaves).
inline MomentRange box_moment_range(const Box& b, double omega, double r_max, double d_min) {
  const double cx[4] = {b.xlo, b.xhi, b.xhi, b.xlo}, cy[4] = {b.ylo, b.ylo, b.yhi, b.yhi};
  const double up = 1.0 + 4.0 * std::numeric_limits<double>::epsilon();
  if (omega == 0.0) return {-b.xhi, -b.xlo};  // g = -x1 exactly
  const double xr = rotation_centre(omega);
  const double axr = std::abs(xr);
  double e1_max = -1.0, e1_min = 1.0, d_max = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double dx = cx[k] - xr, dy = cy[k];
    // e1 = dx / d: the slack below covers the rounding; hypot only where dx^2 could overflow.
    const double d = axr < 1e100 ? std::sqrt(dx * dx + dy * dy) : std::hypot(dx, dy);
    d_max = std::max(d_max, d * up);
    if (d > 0.0) {
      e1_max = std::max(e1_max, dx / d);
      e1_min = std::min(e1_min, dx / d);
    }
  }
  const bool straddles_axis = b.ylo <= 0.0 && b.yhi >= 0.0;
  if (straddles_axis && b.xhi >= xr) e1_max = 1.0;
  if (straddles_axis && b.xlo <= xr) e1_min = -1.0;
  // d_min is rounded down: both uses below are then safe.
  // |x_r| e1 - sgn D cancels when |x_r| >> D (omega -> 0): a rounding
  // allowance of a few ulps of the terms keeps the bound on the safe side
  // (there the first-order bound is the tighter and is chosen anyway).
  const double slack = 16.0 * std::numeric_limits<double>::epsilon() * (axr + d_max + r_max);
  double hi = axr * e1_max + (omega > 0.0 ? -d_min : d_max) + slack;
  double lo = axr * e1_min + (omega > 0.0 ? -d_max : d_min) - slack;
  return {std::max(lo, -r_max), std::min(hi, r_max)};
}

// The zeroth-order bounds above on the box B.
inline MomentRange box_moment_range(const Box& b, double omega) {
  const double d_min = omega == 0.0 ? 0.0 : box_to_axis_segment_below(b, rotation_centre(omega), rotation_centre(omega));
  return box_moment_range(b, omega, box_reach(b), d_min);
}

}  // namespace pullbounds::mechanics
