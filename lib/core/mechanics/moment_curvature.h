#pragma once
// How fast a support point's moment can bend as rho varies (docs/theory.md §9),
// and the small planar geometry the certified cells need. Pure functions:
// thread-safe.
//
// The moment in geometric form. With the COR P = (x_r, 0), x_r = -1/omega,
// the velocity is v(x) = omega perp(x - P) (perp(a) = (-a2, a1)), so
//
//   g(x; omega) = -(x1 v2 - x2 v1) / |v| = -sgn(omega) x . e(x),
//   e(x) = (x - P) / |x - P|        (unit vector from the COR to x).
//
// As rho varies at fixed omega the contact frame turns at unit rate, so a
// support point at radius r = |x - contact| moves on a circle: x(t) =
// r (cos t, sin t), |x'| = r, |x''| = r. With h(x) = x . e(x), D = |x - P|,
// Q = I - e e^T (|Q| = 1):
//
//   grad h = e + Q x / D                          |grad h| <= 1 + r / D
//   Hess h = 2 Q / D + x_k d2 e_k                 d2 e_k[u, u] = -(2 a u + (1 - 3 a^2) e)_k / D^2
//                                                 (a = e . u, |u| = 1)
// |2 a u + (1 - 3 a^2) e|^2 = 1 + 2 a^2 - 3 a^4 <= 4/3 (at a^2 = 1/3), so
// |u^T Hess h u| <= 2 / D + (2 / sqrt 3) r / D^2, and
//
//   |d2 g / drho2| = |x'^T Hess h x' + grad h . x''|
//                  <= r + 3 r^2 / D + (2 / sqrt 3) r^3 / D^2     (*)
//
// for every rho and omega at which the point keeps a distance >= D from the
// COR (omega = 0, D = inf: g = -x1 and (*) gives r, exact). (*) is
// homogeneous of degree 1 in lengths, so it holds in scaled units too.
// Linear interpolation of a C2 function on a cell of width w errs by at most
// M2 w^2 / 8, which is the lift E_i of docs/theory.md §9. Where D can reach 0 the
// bound fails and the cell uses |g| <= r instead (|x . e| <= |x|).

#include <cmath>
#include "pullbounds/angles.h"
#include <limits>

namespace pullbounds::mechanics {

inline constexpr double kTwoOverSqrt3 = 1.1547005383792517;  // 2 / sqrt(3), rounded up

// (*) above: sup |d2 g / drho2| for a point at radius r kept >= distance D from the COR.
inline double moment_curvature_bound(double r, double D) {
  if (!(D > 0.0)) return std::numeric_limits<double>::infinity();
  if (std::isinf(D)) return r;
  const double u = r / D;
  return r * (1.0 + 3.0 * u + kTwoOverSqrt3 * u * u);
}

// The distance D at which the second-order lift (*) w^2 / 8 equals r: closer
// to the COR than this, |g| <= r is the better bound. Solves
// (2/sqrt 3) u^2 + 3 u + 1 = 8 / w^2 for u = r / D.
inline double zeroth_order_distance(double r, double w) {
  const double c = 8.0 / (w * w) - 1.0;
  const double u = (-3.0 + std::sqrt(9.0 + 4.0 * kTwoOverSqrt3 * c)) / (2.0 * kTwoOverSqrt3);
  return u > 0.0 ? r / u : std::numeric_limits<double>::infinity();
}

// Axis-aligned box.
struct Box {
  double xlo, xhi, ylo, yhi;
};

// Bounding box of the arc r (cos t, sin t), t in [t0, t1] (t1 - t0 < pi):
// the end points plus the extreme points of the axis directions it passes.
inline Box arc_box(double r, double t0, double t1) {
  Box b{r * std::cos(t0), r * std::cos(t0), r * std::sin(t0), r * std::sin(t0)};
  auto add = [&b](double x, double y) {
    b.xlo = std::min(b.xlo, x);
    b.xhi = std::max(b.xhi, x);
    b.ylo = std::min(b.ylo, y);
    b.yhi = std::max(b.yhi, y);
  };
  add(r * std::cos(t1), r * std::sin(t1));
  const double quarter = 0.5 * kPi;
  for (double k = std::ceil(t0 / quarter); k * quarter <= t1; k += 1.0) {
    const int q = static_cast<int>(std::fmod(std::fmod(k, 4.0) + 4.0, 4.0));
    add(q == 0 ? r : (q == 2 ? -r : 0.0), q == 1 ? r : (q == 3 ? -r : 0.0));
  }
  return b;
}

// The gaps (>= 0, exact) between a box and the segment [x0, x1] x {0} of the
// x-axis along each axis (x1 may be +inf, x0 -inf).
struct AxisGap {
  double dx, dy;
};
inline AxisGap box_axis_gap(const Box& b, double x0, double x1) {
  return {b.xhi < x0 ? x0 - b.xhi : (b.xlo > x1 ? b.xlo - x1 : 0.0),
          b.ylo > 0.0 ? b.ylo : (b.yhi < 0.0 ? -b.yhi : 0.0)};
}

// Distance from a box to that segment.
inline double box_to_axis_segment(const Box& b, double x0, double x1) {
  const AxisGap g = box_axis_gap(b, x0, x1);
  // hypot(a, +-0) = |a| exactly (C11 F.10.4.3), and both gaps are >= 0: the
  // common cases (the box straddles the axis, or overlaps the segment in x)
  // without the call, with the same result.
  if (g.dy == 0.0) return g.dx;
  if (g.dx == 0.0) return g.dy;
  return std::hypot(g.dx, g.dy);
}

// The same distance rounded down (a lower bound however the sums round:
// dx^2, dy^2 and their sum are within 1.5 eps of the truth, the sqrt halves
// that and adds half an ulp, < 1.5 eps in all), by sqrt instead of hypot
// (the outer solver calls it per leaf and evaluation); hypot only where the
// squares could overflow.
inline double box_to_axis_segment_below(const Box& b, double x0, double x1) {
  const AxisGap g = box_axis_gap(b, x0, x1);
  const double d = g.dx < 1e150 && g.dy < 1e150 ? std::sqrt(g.dx * g.dx + g.dy * g.dy) : std::hypot(g.dx, g.dy);
  return d * (1.0 - 4.0 * std::numeric_limits<double>::epsilon());
}

}  // namespace pullbounds::mechanics
