#pragma once
// Named outward roundings. A bound computed in floating point must bound the
// real quantity it approximates; where the computation is a short chain of
// correctly rounded operations its relative error is bounded, and the result
// is moved outwards by a named margin instead of an inline (1 + 1e-15):
//
//   kFewOps  a handful of correctly rounded operations (+, *, /, sqrt, abs,
//            max): each adds at most eps/2 = 1.1e-16 relative, so 1e-15
//            covers up to nine of them.
//   kLibm    a libm function of such a result (sin, cos, exp and short sums
//            of them): glibc's are within a few ulp, 1e-14 covers it.
//   kSums    sums and products over many terms (a polygon's area over its
//            vertices, the product of three rounded bounds): 1e-12.
//
// up(x, r) = x (1 + r) and down(x, r) = x (1 - r) move a non-negative x up
// or down by the relative margin r (callers keep x >= 0 or say why not).
// The products are exactly the inline forms they replace, so results are
// bit-identical.

namespace pullbounds::geometry {

inline constexpr double kFewOps = 1e-15;
inline constexpr double kLibm = 1e-14;
inline constexpr double kSums = 1e-12;

inline double up(double x, double relative) { return x * (1.0 + relative); }
inline double down(double x, double relative) { return x * (1.0 - relative); }

}  // namespace pullbounds::geometry
