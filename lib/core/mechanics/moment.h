#pragma once
// The friction moment about the contact (docs/theory.md §2-§4), contact frame,
// mu = 1, unit pressure. The body twist at the contact is (0, 1, omega); a
// body point x moves with v(x) = (-omega x2, 1 + omega x1) and
//
//   g(x; omega)      = -(x1 + omega |x|^2) / |v(x)|
//   dg/domega (x)    = -x2^2 / |v(x)|^3
//
// with |v|^2 = 1 + 2 omega x1 + omega^2 |x|^2. At the rotation centre
// (x_r, 0), x_r = -1/omega, |v| = 0 and the moment is set-valued in
// [-|x_r|, |x_r|]; there we return value 0 and derivative 0 and the solvers
// add the two explicit COR points instead (docs/theory.md §3).
// Pure functions: thread-safe.

#include <cmath>

namespace pullbounds::mechanics {

// Below this speed (metres per metre of travel) a point counts as the COR itself.
inline constexpr double kCorSpeedEpsilon = 1e-12;

struct MomentValue {
  double g;       // metres (moment per unit normal force)
  double dg;      // d g / d omega, metres^2 per radian
};

inline MomentValue moment(double x1, double x2, double omega) {
  // Cross-product form -(x1 v2 - x2 v1) / |v|: no cancellation near the COR.
  const double v1 = -omega * x2, v2 = 1.0 + omega * x1;
  const double speed2 = v1 * v1 + v2 * v2;
  const double speed = std::sqrt(speed2);
  // Branch-free (a select, not a jump) so that loops over the support points
  // vectorise where the caller's file allows it (-fno-math-errno
  // -fno-trapping-math).
  const bool at_cor = speed < kCorSpeedEpsilon;
  // The divisors are replaced by 1 on the discarded lane, so no lane divides
  // by zero: without that GCC keeps the select as control flow and the loop
  // stays scalar. Off the COR the arithmetic is unchanged (bit-identical).
  const double s = at_cor ? 1.0 : speed;
  const double s2 = at_cor ? 1.0 : speed2;
  const double g = -(x1 * v2 - x2 * v1) / s;
  const double dg = -x2 * x2 / (s2 * s);
  return {at_cor ? 0.0 : g, at_cor ? 0.0 : dg};
}

// Rotation-centre abscissa x_r = -1/omega (contact frame), +-inf at omega = 0.
inline double rotation_centre(double omega) { return -1.0 / omega; }

}  // namespace pullbounds::mechanics
