#include "lp/three_row_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pullbounds::solve::simplex_kernels {
namespace {
// Four interleaved partial sums (lane j mod 4; the tail in lane 0),
// combined in a fixed order: independent add chains, and the same bits at
// every vector width. The lanes are a GCC vector of four doubles: partial
// sums kept in an array live in memory, and each add then waits for a store
// (measured: ~3x slower on 600 columns); lane-wise IEEE operations, no FMA
// (this file is built with -ffp-contract=off). (Eight lanes: GCC 12 turns
// the comparisons of a vector of eight doubles into scalar ones.)
constexpr int kLanes = 4;
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));
typedef long long LaneMask __attribute__((vector_size(kLanes * sizeof(long long))));
// Loaded through a reference (a function returning a vector of doubles has
// another ABI in the clones without AVX).
inline void load_lanes(Lanes& v, const double* p) { std::memcpy(&v, p, sizeof v); }
inline double combined(const Lanes& a) { return (a[0] + a[1]) + (a[2] + a[3]); }
}  // namespace

// Each function is documented where it is declared (lp/three_row_kernels.h).
__attribute__((target_clones("avx512f", "avx2", "default")))
double price_columns(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                     const double* __restrict up, const int8_t* __restrict st, int n, double p0, double p1, double p2,
                     bool phase_one, double* __restrict gain) {
  for (int j = 0; j < n; ++j) gain[j] = st[j];
  for (int j = 0; j < n; ++j) {
    const double s = gain[j];  // 0 lower, 1 upper, 2 basic (ThreeRowSimplex's codes)
    const double c = phase_one ? 0.0 : cost[j];
    const double d = c - (p0 + p1 * x[j] + p2 * y[j]);
    const bool live = (s != 2.0) & (up[j] > 0.0);
    gain[j] = live ? (s == 0.0 ? -d : d) : 0.0;
  }
  // Four independent maxima (the reduction does not vectorise; this keeps the pipeline full).
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    m0 = gain[j] > m0 ? gain[j] : m0;
    m1 = gain[j + 1] > m1 ? gain[j + 1] : m1;
    m2 = gain[j + 2] > m2 ? gain[j + 2] : m2;
    m3 = gain[j + 3] > m3 ? gain[j + 3] : m3;
  }
  for (; j < n; ++j) m0 = gain[j] > m0 ? gain[j] : m0;
  return std::max(std::max(m0, m1), std::max(m2, m3));
}

__attribute__((target_clones("avx512f", "avx2", "default")))
void dual_ratios(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                 const double* __restrict up, const double* __restrict at_cap, int n, PivotRow row,
                 double* __restrict numerator, double* __restrict pivot) {
  for (int j = 0; j < n; ++j) ratio_core(row, cost[j], x[j], y[j], up[j], !(at_cap[j] > 0.0), true, numerator[j], pivot[j]);
}

__attribute__((target_clones("avx512f", "avx2", "default")))
void flag_candidates(const double* __restrict numerator, const double* __restrict pivot, int n, double limit,
                     uint8_t* __restrict keep) {
  for (int j = 0; j < n; ++j) keep[j] = (numerator[j] <= limit * pivot[j]) & (numerator[j] < kInf);
}

__attribute__((target_clones("avx512f", "avx2", "default")))
Eigen::Vector3d assign_bounds(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                              const double* __restrict up, int n, double p0, double p1, double p2, double tol,
                              double* __restrict at_cap) {
  const Lanes zero = {};
  Lanes s0 = zero, s1 = zero, s2 = zero;
  int j = 0;
  for (; j + kLanes <= n; j += kLanes) {
    Lanes xj, yj, u, c, old;
    load_lanes(xj, x + j);
    load_lanes(yj, y + j);
    load_lanes(u, up + j);
    load_lanes(c, cost + j);
    load_lanes(old, at_cap + j);
    const Lanes d = c - (p0 + p1 * xj + p2 * yj);
    const LaneMask capped = (u > 0.0) & ((d < -tol) | ((old > 0.0) & ~(d > tol)));
    const Lanes m = capped ? u : zero;
    std::memcpy(at_cap + j, &m, sizeof m);
    s0 += m;
    s1 += m * xj;
    s2 += m * yj;
  }
  double t0 = s0[0], t1 = s1[0], t2 = s2[0];
  for (; j < n; ++j) {
    const double d = cost[j] - (p0 + p1 * x[j] + p2 * y[j]);
    const double u = up[j];
    const bool capped = (u > 0.0) & ((d < -tol) | ((at_cap[j] > 0.0) & !(d > tol)));
    const double m = capped ? u : 0.0;
    at_cap[j] = m;
    t0 += m;
    t1 += m * x[j];
    t2 += m * y[j];
  }
  s0[0] = t0;
  s1[0] = t1;
  s2[0] = t2;
  return {combined(s0), combined(s1), combined(s2)};
}

__attribute__((target_clones("avx512f", "avx2", "default")))
void statuses_from_bounds(const double* __restrict at_cap, int n, int8_t* __restrict st) {
  for (int j = 0; j < n; ++j) {
    const int8_t basic = st[j] == 2, capped = at_cap[j] > 0.0;
    st[j] = static_cast<int8_t>(basic * 2 + (1 - basic) * capped);
  }
}

__attribute__((target_clones("avx512f", "avx2", "default")))
Eigen::Vector3d moved_mass(const double* __restrict m, const double* __restrict x, const double* __restrict y, int n) {
  const Lanes zero = {};
  Lanes s0 = zero, s1 = zero, s2 = zero;
  int j = 0;
  for (; j + kLanes <= n; j += kLanes) {
    Lanes mj, xj, yj;
    load_lanes(mj, m + j);
    load_lanes(xj, x + j);
    load_lanes(yj, y + j);
    s0 += mj;
    s1 += mj * xj;
    s2 += mj * yj;
  }
  for (; j < n; ++j) {
    s0[0] += m[j];
    s1[0] += m[j] * x[j];
    s2[0] += m[j] * y[j];
  }
  return {combined(s0), combined(s1), combined(s2)};
}

__attribute__((target_clones("avx512f", "avx2", "default")))
void lane_dots(const double* __restrict v, const double* __restrict w, const double* __restrict m, int n,
               double& sv, double& sw) {
  Lanes a = {}, b = {};
  int j = 0;
  if (w == nullptr) {
    for (; j + kLanes <= n; j += kLanes) {
      Lanes vj, mj;
      load_lanes(vj, v + j);
      load_lanes(mj, m + j);
      a += vj * mj;
    }
    for (; j < n; ++j) a[0] += v[j] * m[j];
  } else {
    for (; j + kLanes <= n; j += kLanes) {
      Lanes vj, wj, mj;
      load_lanes(vj, v + j);
      load_lanes(wj, w + j);
      load_lanes(mj, m + j);
      a += vj * mj;
      b += wj * mj;
    }
    for (; j < n; ++j) {
      a[0] += v[j] * m[j];
      b[0] += w[j] * m[j];
    }
  }
  sv = combined(a);
  sw = combined(b);
}

}  // namespace pullbounds::solve::simplex_kernels
