#pragma once
// Range of sin over [a, b] (b - a < 2 pi): the end values, widened to 1 and -1
// where a maximum (pi/2 + 2 pi k) or minimum (-pi/2 + 2 pi k) of sin lies in
// [a, b]. Cells bounded in the form k0 + k1 sin(rho) need it (the certified
// and outer cells, their union). Pure, header-only.

#include <algorithm>
#include "pullbounds/angles.h"
#include <cmath>

namespace pullbounds::mechanics {

inline void sin_range(double a, double b, double& lo, double& hi) {
  lo = std::min(std::sin(a), std::sin(b));
  hi = std::max(std::sin(a), std::sin(b));
  for (double k = std::ceil((a - 0.5 * kPi) / (2 * kPi)); 0.5 * kPi + 2 * kPi * k <= b; k += 1) hi = 1.0;
  for (double k = std::ceil((a + 0.5 * kPi) / (2 * kPi)); -0.5 * kPi + 2 * kPi * k <= b; k += 1) lo = -1.0;
}

// True when sin is monotone on [a, b] (b - a < pi) up to its ends: no
// extremum pi/2 + k pi lies inside (a + e, b - e), e = 1e-15 (1 + |a| + |b|).
// The allowance e matters at the grid nodes +-pi/2, which round to doubles a
// few 1e-17 away from the true extremum: a cell ending there is monotone but
// for a sliver over which sin varies by < e^2 / 2 (< 1e-29), far below the
// round-off padding every caller adds to its lines in sin(rho). Without it
// (cos(a) cos(b) > 0) every cell starting at the double pi/2 was refused.
inline bool sin_monotone(double a, double b) {
  const double e = 1e-15 * (1.0 + std::abs(a) + std::abs(b));
  const double k = std::ceil((a + e - 0.5 * kPi) / kPi);
  return !(0.5 * kPi + kPi * k < b - e);
}

}  // namespace pullbounds::mechanics
