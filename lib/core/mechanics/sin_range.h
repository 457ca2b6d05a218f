#pragma once
// Range of sin over [a, b] (b - a < 2 pi): the end values, widened to 1 and -1
// where a maximum (pi/2 + 2 pi k) or minimum (-pi/2 + 2 pi k) of sin lies in
// [a, b]. Cells bounded in the form k0 + k1 sin(rho) need it (the certified
// and outer cells, their union). Pure, header-only.

#include <algorithm>
#include <cmath>

namespace pullbounds::mechanics {

inline void sin_range(double a, double b, double& lo, double& hi) {
  lo = std::min(std::sin(a), std::sin(b));
  hi = std::max(std::sin(a), std::sin(b));
  for (double k = std::ceil((a - 0.5 * M_PI) / (2 * M_PI)); 0.5 * M_PI + 2 * M_PI * k <= b; k += 1) hi = 1.0;
  for (double k = std::ceil((a + 0.5 * M_PI) / (2 * M_PI)); -0.5 * M_PI + 2 * M_PI * k <= b; k += 1) lo = -1.0;
}

}  // namespace pullbounds::mechanics
