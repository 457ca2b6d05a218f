#include "lp/weak_dual_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pullbounds::solve {

namespace {

constexpr double kInfCap = std::numeric_limits<double>::infinity();
constexpr int kLanes = 8;  // independent accumulators: the loops vectorise (any order is covered, see the header)

// Column k's reduced cost d_k = c_k - pi . (1, x_k, y_k), and the sum of its
// operands' magnitudes (what bounds its rounding, see the header).
inline double reduced_cost(const double* cost, const double* x, const double* y, int k, double pi0, double pi1,
                           double pi2) {
  return cost[k] - pi0 - pi1 * x[k] - pi2 * y[k];
}
inline double operand_sum(const double* cost, const double* x, const double* y, int k, double pi0, double pi1,
                          double pi2) {
  return std::abs(cost[k]) + std::abs(pi0) + std::abs(pi1 * x[k]) + std::abs(pi2 * y[k]);
}

// Pass 1 over the uncapped columns (u_j = +inf): the smallest reduced cost
// (<= 0) and the largest operand sum; also counts the capped columns
// (0 < u_j < inf). Branch-free, one clone per vector width.
struct UncappedScan {
  double d_min = 0.0, s_max = 0.0;
  long capped = 0;
};
__attribute__((target_clones("avx512f", "avx2", "default")))
UncappedScan scan_uncapped(const double* cost, const double* x, const double* y, const double* up, int n, double pi0,
                           double pi1, double pi2) {
  double dmin[kLanes] = {}, smax[kLanes] = {};
  long capped[kLanes] = {};
  int j = 0;
  for (; j + kLanes <= n; j += kLanes)
    for (int l = 0; l < kLanes; ++l) {
      const int k = j + l;
      const bool open = up[k] == kInfCap;
      const double d = reduced_cost(cost, x, y, k, pi0, pi1, pi2);
      const double s = operand_sum(cost, x, y, k, pi0, pi1, pi2);
      const double dd = open ? d : 0.0, ss = open ? s : 0.0;
      dmin[l] = dd < dmin[l] ? dd : dmin[l];
      smax[l] = ss > smax[l] ? ss : smax[l];
      capped[l] += (up[k] > 0.0 && up[k] < kInfCap) ? 1 : 0;
    }
  UncappedScan out;
  for (; j < n; ++j) {
    const bool open = up[j] == kInfCap;
    const double d = reduced_cost(cost, x, y, j, pi0, pi1, pi2);
    const double s = operand_sum(cost, x, y, j, pi0, pi1, pi2);
    if (open) {
      out.d_min = std::min(out.d_min, d);
      out.s_max = std::max(out.s_max, s);
    }
    out.capped += (up[j] > 0.0 && up[j] < kInfCap) ? 1 : 0;
  }
  for (int l = 0; l < kLanes; ++l) {
    out.d_min = std::min(out.d_min, dmin[l]);
    out.s_max = std::max(out.s_max, smax[l]);
    out.capped += capped[l];
  }
  return out;
}

// Pass 2 over the capped columns: sum u_j min(0, d_j) and sum u_j (|c_j| +
// |pi0| + |pi1 x_j| + |pi2 y_j|); a column fixed at 0, an uncapped one or a
// NaN cap counts with weight 0. Also counts the uncapped columns.
struct CappedSum {
  double value = 0.0, total = 0.0;
  long uncapped = 0;
};
__attribute__((target_clones("avx512f", "avx2", "default")))
CappedSum sum_capped(const double* cost, const double* x, const double* y, const double* up, int n, double pi0,
                     double pi1, double pi2) {
  double v[kLanes] = {}, t[kLanes] = {};
  long open[kLanes] = {};
  int j = 0;
  for (; j + kLanes <= n; j += kLanes)
    for (int l = 0; l < kLanes; ++l) {
      const int k = j + l;
      const double cap = up[k] > 0.0 && up[k] < kInfCap ? up[k] : 0.0;
      const double d = reduced_cost(cost, x, y, k, pi0, pi1, pi2);
      v[l] += cap * (d < 0.0 ? d : 0.0);
      t[l] += cap * operand_sum(cost, x, y, k, pi0, pi1, pi2);
      open[l] += up[k] == kInfCap ? 1 : 0;
    }
  CappedSum out;
  for (; j < n; ++j) {
    const double cap = up[j] > 0.0 && up[j] < kInfCap ? up[j] : 0.0;
    const double d = reduced_cost(cost, x, y, j, pi0, pi1, pi2);
    out.value += cap * std::min(0.0, d);
    out.total += cap * operand_sum(cost, x, y, j, pi0, pi1, pi2);
    out.uncapped += up[j] == kInfCap ? 1 : 0;
  }
  for (int l = 0; l < kLanes; ++l) {
    out.value += v[l];
    out.total += t[l];
    out.uncapped += open[l];
  }
  return out;
}

}  // namespace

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
  // Pass 1 unless every column is known capped: lower pi0 until every
  // uncapped column has d_j >= 0 exactly (see the header; the allowance
  // covers the rounding of d_j and of pi0).
  bool need_capped = true;
  if (columns.caps != Caps::Boxed) {
    const UncappedScan scan = scan_uncapped(cost, x, y, up, n, pi0, pi1, pi2);
    if (scan.d_min < 0.0 || scan.s_max > 0.0)
      pi0 = pi0 + scan.d_min - 16.0 * u * (scan.s_max + std::abs(pi0) + std::abs(scan.d_min));
    need_capped = scan.capped > 0;
  }
  double value =
      pi0 * b[0] + (pi1 * b[1] - std::abs(pi1) * columns.range_x) + (pi2 * b[2] - std::abs(pi2) * columns.range_y);
  double total = std::abs(pi0 * b[0]) + std::abs(pi1) * (std::abs(b[1]) + columns.range_x) +
                 std::abs(pi2) * (std::abs(b[2]) + columns.range_y);
  // Every column counts as a term of the margin, whether or not pass 2 runs
  // (a column with weight 0 adds 0 exactly).
  const int terms = 3 + n;
  if (need_capped) {
    const CappedSum sum = sum_capped(cost, x, y, up, n, pi0, pi1, pi2);
    if (sum.uncapped > 0 && columns.caps == Caps::Boxed) {
      // The hint was wrong: the first pass is needed after all.
      ThreeRowSimplex::Columns checked = columns;
      checked.caps = Caps::Check;
      return weak_dual_bound(checked, cost, b, pi);
    }
    value += sum.value;
    total += sum.total;
  }
  return {value, 2.0 * (terms + 8) * u * total, pi0};
}

}  // namespace pullbounds::solve
