#include "pullbounds/tabulated_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds {

TabulatedCurve::TabulatedCurve(const FourierSeries& series, Side side, int cells) {
  if (cells < 8 || (cells & (cells - 1)) != 0) throw std::invalid_argument("TabulatedCurve: cells must be a power of two >= 8");
  n_ = cells;
  const double h = 2.0 * kPi / cells;
  inv_h_ = 1.0 / h;
  inv_n_ = 1.0 / cells;
  // The fourth-derivative bound M4 and the Hermite remainder h^4 M4 / 384.
  double m4 = (std::abs(series.kink_zero) + std::abs(series.kink_pi)) / 16.0;
  for (int k = 1; k <= series.order(); ++k) {
    const double k4 = static_cast<double>(k) * k * k * k;
    m4 += k4 * (std::abs(series.a[static_cast<size_t>(k)]) + std::abs(series.b[static_cast<size_t>(k)]));
  }
  std::vector<double> v(static_cast<size_t>(cells) + 1), d(static_cast<size_t>(cells) + 1);
  double vmax = 0.0;
  for (int j = 0; j <= cells; ++j) {
    const auto e = series.evaluate(-kPi + j * h);
    v[static_cast<size_t>(j)] = e.value;
    d[static_cast<size_t>(j)] = e.derivative;  // at a kink: the mean of the one-sided slopes
    vmax = std::max(vmax, std::abs(e.value));
  }
  // Rounding: node values (O(K) terms), the cubic's arithmetic; generous.
  const double eps = std::numeric_limits<double>::epsilon();
  margin_ = std::pow(h, 4) * m4 / 384.0 + 64.0 * eps * (series.order() + 4) * (1.0 + vmax);
  const double shift = side == Side::Upper ? margin_ : -margin_;
  coeff_.resize(4 * static_cast<size_t>(cells));
  const int zero = cells / 2;  // rho = 0; nodes 0 and n are rho = -pi and pi
  for (int j = 0; j < cells; ++j) {
    double d0 = d[static_cast<size_t>(j)], d1 = d[static_cast<size_t>(j) + 1];
    // One-sided slopes at the kinks: f'(0+-) = mean +- kink_zero / 2, f'(pi+-) = mean +- kink_pi / 2.
    if (j == zero) d0 += 0.5 * series.kink_zero;
    if (j + 1 == zero) d1 -= 0.5 * series.kink_zero;
    if (j == 0) d0 += 0.5 * series.kink_pi;
    if (j + 1 == cells) d1 -= 0.5 * series.kink_pi;
    const double v0 = v[static_cast<size_t>(j)], v1 = v[static_cast<size_t>(j) + 1];
    const double D0 = h * d0, D1 = h * d1;
    double* c = &coeff_[4 * static_cast<size_t>(j)];
    c[0] = v0 + shift;
    c[1] = D0;
    c[2] = 3.0 * (v1 - v0) - 2.0 * D0 - D1;
    c[3] = 2.0 * (v0 - v1) + D0 + D1;
  }
}

}  // namespace pullbounds
