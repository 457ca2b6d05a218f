#include "solve/weak_dual_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pullbounds::solve {

WeakDualBound weak_dual_bound(const ThreeRowSimplex::Columns& columns, const double* cost, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& pi) {
  using Caps = ThreeRowSimplex::Columns::Caps;
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;  // unit round-off, 2^-53
  const int n = columns.n;
  const double* x = columns.x;
  const double* y = columns.y;
  const double* up = columns.upper;
  double pi0 = pi[0];
  const double pi1 = pi[1], pi2 = pi[2];
  // Uncapped columns: lower pi0 until every one of them has d_j >= 0 exactly
  // (see the header; the allowance covers the rounding of d_j and of pi0).
  if (columns.caps != Caps::Boxed) {
    double d_min = 0.0, s_max = 0.0;
    for (int j = 0; j < n; ++j) {
      if (!(up[j] > 0.0) || std::isfinite(up[j])) continue;
      const double d = cost[j] - pi0 - pi1 * x[j] - pi2 * y[j];
      d_min = std::min(d_min, d);
      s_max = std::max(s_max, std::abs(cost[j]) + std::abs(pi0) + std::abs(pi1 * x[j]) + std::abs(pi2 * y[j]));
    }
    if (d_min < 0.0 || s_max > 0.0) pi0 = pi0 + d_min - 16.0 * u * (s_max + std::abs(pi0) + std::abs(d_min));
  }
  double value =
      pi0 * b[0] + (pi1 * b[1] - std::abs(pi1) * columns.range_x) + (pi2 * b[2] - std::abs(pi2) * columns.range_y);
  double total = std::abs(pi0 * b[0]) + std::abs(pi1) * (std::abs(b[1]) + columns.range_x) +
                 std::abs(pi2) * (std::abs(b[2]) + columns.range_y);
  int terms = 3;
  {
    // Four partial sums (independent add chains; the error bound holds for
    // any order of summation).
    double v[4] = {0.0, 0.0, 0.0, 0.0}, t[4] = {0.0, 0.0, 0.0, 0.0};
    int uncapped = 0;
    auto term = [&](int j, int lane) {
      uncapped += up[j] == std::numeric_limits<double>::infinity();
      // Branch-free: a column fixed at 0, an uncapped one (settled above) or
      // a NaN cap counts with weight 0.
      const double cap = up[j] > 0.0 && up[j] < std::numeric_limits<double>::infinity() ? up[j] : 0.0;
      const double d = cost[j] - pi0 - pi1 * x[j] - pi2 * y[j];
      v[lane] += cap * std::min(0.0, d);
      t[lane] += cap * (std::abs(cost[j]) + std::abs(pi0) + std::abs(pi1 * x[j]) + std::abs(pi2 * y[j]));
    };
    int j = 0;
    for (; j + 4 <= n; j += 4)
      for (int lane = 0; lane < 4; ++lane) term(j + lane, lane);
    for (; j < n; ++j) term(j, 0);
    if (uncapped > 0 && columns.caps == Caps::Boxed) {
      // The hint was wrong: the first pass is needed after all.
      ThreeRowSimplex::Columns checked = columns;
      checked.caps = Caps::Check;
      return weak_dual_bound(checked, cost, b, pi);
    }
    value += (v[0] + v[1]) + (v[2] + v[3]);
    total += (t[0] + t[1]) + (t[2] + t[3]);
    terms += n;
  }
  return {value, 2.0 * (terms + 8) * u * total, pi0};
}

}  // namespace pullbounds::solve
