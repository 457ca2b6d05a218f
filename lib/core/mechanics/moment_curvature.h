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
// r (cos t, sin t), x' = r u (u the unit tangent, u . x = 0), x'' = -x.
// With h(x) = x . e(x), D = |x - P|, Q = I - e e^T and a = e . u:
//
//   grad h = e + Q x / D,   Hess h = 2 Q / D + x_k d2 e_k,
//   d2 e_k[u, u] = -(2 a u + (1 - 3 a^2) e)_k / D^2.
//
// Along the circle u . x = 0 and x . e = h, and since u is x turned by a
// quarter, a^2 = (e . u)^2 = 1 - (e . x / r)^2 = 1 - q^2 with q = h / r in
// [-1, 1]. So
//
//   d2h/dt2 = x'^T Hess h x' + grad h . x''
//           = r^2 (2 (1 - a^2) / D - (1 - 3 a^2) h / D^2) - h - (r^2 - h^2) / D
//           = r (-q + (3 q^2 - 1) U + (2 - 3 q^2) q U^2),      U = r / D,
//
// exactly (also checked against central differences in
// tests/derived_constants_test.cpp). Each term is largest at q = -1 (|q| <= 1,
// |3 q^2 - 1| <= 2, |(2 - 3 q^2) q| <= 1, all three attained there), so
//
//   |d2 g / drho2| = |d2h/dt2| <= r (1 + U)^2 = r + 2 r^2 / D + r^3 / D^2     (*)
//
// for every rho and omega at which the point keeps a distance >= D from the
// COR, with equality for the point between the contact and the COR on the
// frame's axis (q = -1), so no bound in r and D alone is tighter. At omega = 0
// (D = inf) g = -x1 and (*) gives r, exact. (*) is homogeneous of degree 1 in
// lengths, so it holds in scaled units too. Linear interpolation of a C2
// function on a cell of width w errs by at most M2 w^2 / 8, which is the lift
// E_i of docs/theory.md §9. Where D can reach 0 the bound fails and the cell
// uses |g| <= r instead (|x . e| <= |x|).
//
// Rounding: (1 + U)^2 takes an add and two products, and U a division, each
// within half an ulp, so the computed r (1 + U)^2 is within 4 eps of the
// exact one; kCurvatureRoundUp covers that, and the callers' round-off
// allowance covers the rest of the lift's arithmetic.

#include <algorithm>
#include <cmath>
#include <limits>

namespace pullbounds::mechanics {

inline constexpr double kTwoOverSqrt3 = 1.1547005383792517;  // 2 / sqrt(3), rounded up
inline constexpr double kCurvatureRoundUp = 1.0 + 8.0 * std::numeric_limits<double>::epsilon();

// (*) above, given U = r / D (U = 0 at D = inf): sup |d2 g / drho2| / r.
// The one formula of the lifts (NodeProblem's lift_pass inlines it).
inline double moment_curvature_factor(double U) { return (1.0 + U) * (1.0 + U) * kCurvatureRoundUp; }

// (*) above: sup |d2 g / drho2| for a point at radius r kept >= distance D from the COR.
inline double moment_curvature_bound(double r, double D) {
  if (!(D > 0.0)) return std::numeric_limits<double>::infinity();
  if (std::isinf(D)) return r * kCurvatureRoundUp;
  return r * moment_curvature_factor(r / D);
}

// The distance D at which the second-order lift (*) w^2 / 8 equals r: closer
// to the COR than this, |g| <= r is the better bound. Solves
// (1 + U)^2 = 8 / w^2 for U = r / D (no such D when w >= sqrt 8: the lift
// exceeds r at every distance, infinity returned). Which of the two valid
// bounds a point takes is a choice, not a proof step: rounding here can only
// pick the looser one near the switch.
inline double zeroth_order_distance(double r, double w) {
  const double u = std::sqrt(8.0) / w - 1.0;
  return u > 0.0 ? r / u : std::numeric_limits<double>::infinity();
}

// Axis-aligned box.
struct Box {
  double xlo, xhi, ylo, yhi;
};

// |(x, y)| rounded up: x^2, y^2 and their sum are within 1.5 eps (relative)
// of the truth, the sqrt halves that and adds half an ulp, < 1.5 eps in all,
// so the factor 1 + 4 eps covers it (no hypot: the solvers' hot paths; their
// coordinates are scaled, O(1), far from overflow).
inline double norm_up(double x, double y) {
  return std::sqrt(x * x + y * y) * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
}

// The box of the counter-clockwise arc of radius r from (xa, ya) to (xb, yb)
// (an angle below pi/2, so at most one half-axis is crossed): the ends, and
// +-r where a half-axis is crossed (y turns positive at x > 0: the +x
// half-axis, x turns negative at y > 0: +y, and so on). The same box as
// the arc's bounding box without trigonometry.
inline Box arc_box_ends(double xa, double ya, double xb, double yb, double r) {
  Box b{std::min(xa, xb), std::max(xa, xb), std::min(ya, yb), std::max(ya, yb)};
  if (ya < 0.0 && yb >= 0.0) b.xhi = r;
  if (xa > 0.0 && xb <= 0.0) b.yhi = r;
  if (ya > 0.0 && yb <= 0.0) b.xlo = -r;
  if (xa < 0.0 && xb >= 0.0) b.ylo = -r;
  return b;
}

// The point (x, y) turned by an angle d in (0, pi/2) (cos d = c, sin d = s,
// as libm returns them) counter-clockwise (ccw) or clockwise, and a box that
// holds the exact arc between the two. Rounding: c and s are within an ulp
// of the truth and each rotated coordinate takes two products and a sum, so
// the computed end is within 4 eps r of the exact one (r = |(x, y)|); the
// box is widened by 8 eps r_up on every side (r_up >= r, norm_up), which
// also covers the axis tests deciding on a rounded end: a half-axis crossing
// missed or added because an end sits within 4 eps r of the axis changes
// that side of the box by at most r - r cos(8 eps) < eps r.
// Thread-safe; no trigonometry per point.
inline Box turned_arc_box(double x, double y, double c, double s, bool ccw, double r_up) {
  const double sn = ccw ? s : -s;
  const double xt = c * x - sn * y, yt = sn * x + c * y;
  Box b = ccw ? arc_box_ends(x, y, xt, yt, r_up) : arc_box_ends(xt, yt, x, y, r_up);
  const double pad = 8.0 * std::numeric_limits<double>::epsilon() * r_up;
  b.xlo -= pad;
  b.xhi += pad;
  b.ylo -= pad;
  b.yhi += pad;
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
