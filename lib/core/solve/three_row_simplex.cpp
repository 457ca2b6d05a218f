#include "solve/three_row_simplex.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace pullbounds::solve {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Iteration cap: generous multiple of the column count (simplex rarely needs more than ~3 per row).
constexpr int kIterationsPerColumn = 20;
constexpr int kMinIterationCap = 1000;
constexpr double kDegenerateStep = 1e-14;
// Dual path: pivots before falling back to the primal simplex. Warm-started
// solves need a handful; a cold start one per basic column plus the rows.
constexpr int kDualIterationCap = 200;
// The dual ratio test's histogram: bucket b > 0 holds the ratios in
// [2^(b - 50), 2^(b - 49)), bucket 0 every ratio below 2^-49 (zeros too), the
// top bucket every ratio from 2^13 up (+inf too): there the selection takes
// every candidate.
constexpr int kRatioBuckets = 64;
constexpr int kRatioExponentFloor = 1023 - 50;
// The histogram samples every kSampleStride-th column and asks for
// kSampleSafety times the slope (a threshold too low costs a second gather).
constexpr int kSampleStride = 8;
constexpr double kSampleSafety = 2.0;
// Relative margin of the gathering limit over the threshold (see gather_candidates).
constexpr double kLimitMargin = 1e-12;

inline int ratio_bucket(double ratio) {
  uint64_t bits;
  std::memcpy(&bits, &ratio, sizeof bits);
  const int e = static_cast<int>((bits >> 52) & 0x7ff) - kRatioExponentFloor;  // |ratio|'s biased exponent
  return std::clamp(e, 0, kRatioBuckets - 1);
}

// Dantzig pricing over the n real columns, vectorised: gain[j] = the
// improvement rate of moving column j off its bound (d_j = c_j - pi . a_j,
// gain -d_j at the lower bound, d_j at the upper), 0 for basic and fixed
// columns; returns max(0, max_j gain[j]). The same arithmetic per column as a
// scalar loop (no FMA: -ffp-contract=off), so the entering column, the first
// index attaining the maximum, is the one the scalar rule picks. One clone
// per vector width (ifunc).
__attribute__((target_clones("avx512f", "avx2", "default")))
double price_columns(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                     const double* __restrict up, const int8_t* __restrict st, int n, double p0, double p1, double p2,
                     bool phase_one, double* __restrict gain) {
  for (int j = 0; j < n; ++j) {
    const double s = st[j];  // 0 lower, 1 upper, 2 basic (ThreeRowSimplex's codes)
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

// The dual ratio test's per-column arithmetic, vectorised (clones as above):
// for row r of B^-1 (r0, r1, r2) and duals (p0, p1, p2), column j's pivot
// |alpha_j| and, for the columns whose move off their bound helps, the
// numerator of their ratio max(d_j, 0) (+inf for the others: never a
// candidate). No division here: the ratio test compares d_j <= t |alpha_j|
// and divides only for the few candidates it keeps. The same operations per
// column as the scalar loop it replaced.
__attribute__((target_clones("avx512f", "avx2", "default")))
void dual_candidates(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                     const double* __restrict up, const int8_t* __restrict st, int n, double r0, double r1, double r2,
                     double p0, double p1, double p2, double toward, double pivot_floor, double* __restrict numerator,
                     double* __restrict pivot) {
  for (int j = 0; j < n; ++j) {
    const double s = st[j];  // 0 lower, 1 upper, 2 basic
    const double u = up[j];
    const double alpha = r0 + r1 * x[j] + r2 * y[j];
    const double red = cost[j] - (p0 + p1 * x[j] + p2 * y[j]);
    const double side = s == 0.0 ? toward : -toward;  // alpha * side > 0: the column helps
    const double a = std::abs(alpha);
    const double d = std::max(s == 0.0 ? red : -red, 0.0);
    const bool ok = (s != 2.0) & (u > 0.0) & (alpha * side > 0.0) & (a > pivot_floor);
    numerator[j] = ok ? d : kInf;
    pivot[j] = a;
  }
}
}  // namespace

const char* to_string(ThreeRowSimplex::Status status) {
  switch (status) {
    case ThreeRowSimplex::Status::Optimal: return "optimal";
    case ThreeRowSimplex::Status::Infeasible: return "infeasible";
    case ThreeRowSimplex::Status::IterationLimit: return "iteration_limit";
  }
  return "?";
}

Eigen::Vector3d ThreeRowSimplex::column(int j) const {
  if (j < n_) return {1.0, cols_.x[j], cols_.y[j]};
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  if (is_artificial(j))
    e[j - n_] = artificial_sign_[j - n_];
  else
    e[j - n_ - 2] = 1.0;  // slack of row 1 (x) or row 2 (y)
  return e;
}

double ThreeRowSimplex::upper(int j) const {
  if (j < n_) return cols_.upper[j];
  if (is_artificial(j)) return artificial_fixed_ ? 0.0 : kInf;
  return 2.0 * (j == n_ + 3 ? cols_.range_x : cols_.range_y);
}

double ThreeRowSimplex::cost_of(int j, const double* cost, bool phase_one) const {
  if (phase_one) return is_artificial(j) ? 1.0 : 0.0;
  return j >= n_ ? 0.0 : cost[j];
}

bool ThreeRowSimplex::refactor() {
  Eigen::Matrix3d B;
  for (int k = 0; k < 3; ++k) B.col(k) = column(basis_[k]);
  const double det = B.determinant();
  if (!(std::abs(det) > kSingularTolerance)) return false;
  binv_ = B.inverse();
  xb_ = binv_ * rhs_;
  return true;
}

void ThreeRowSimplex::flip_bound(int j) {
  const double u = upper(j);
  if (status_[j] == kLower) {
    status_[j] = kUpper;
    rhs_ -= u * column(j);
  } else {
    status_[j] = kLower;
    rhs_ += u * column(j);
  }
}

void ThreeRowSimplex::flip_passed(size_t count) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;  // sum of the moves of the real columns, +-u_j a_j
  int8_t* st = status_.data();
  for (size_t i = 0; i < count; ++i) {
    const int j = candidates_[i].column;
    if (j >= n_) {
      flip_bound(j);
      continue;
    }
    const double u = cols_.upper[j];
    const double m = st[j] == kLower ? u : -u;  // to the cap adds u_j a_j to the row sums
    st[j] = st[j] == kLower ? kUpper : kLower;
    s0 += m;
    s1 += m * cols_.x[j];
    s2 += m * cols_.y[j];
  }
  rhs_ -= Eigen::Vector3d(s0, s1, s2);
}

void ThreeRowSimplex::recompute_rhs(const Eigen::Vector3d& b) {
  // Ranged rows: row_k . p + s_k = b_k + r_k with s_k in [0, 2 r_k].
  rhs_ = b + Eigen::Vector3d(0.0, cols_.range_x, cols_.range_y);
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  for (int j = 0; j < n_; ++j)
    if (status_[j] == kUpper) {
      const double u = cols_.upper[j];
      s0 += u;
      s1 += u * cols_.x[j];
      s2 += u * cols_.y[j];
    }
  rhs_ -= Eigen::Vector3d(s0, s1, s2);
  for (int j = n_ + 3; j < n_ + kExtra; ++j)
    if (status_[j] == kUpper) rhs_ -= upper(j) * column(j);
}

void ThreeRowSimplex::cold_start(const Eigen::Vector3d& b, bool keep_bounds) {
  // keep_bounds: a failed warm start keeps every nonbasic column at the bound
  // it was at (hundreds sit at U in class K_f); only the three old basic
  // columns drop to 0, so phase 1 repairs a small residual in a few pivots
  // instead of flipping the whole capped set back one column at a time.
  if (keep_bounds && static_cast<int>(status_.size()) == n_ + kExtra) {
    for (int j = 0; j < n_ + kExtra; ++j)
      if (status_[j] == kBasic || j >= n_ || (status_[j] == kUpper && !std::isfinite(cols_.upper[j])))
        status_[j] = kLower;
  } else {
    status_.assign(static_cast<size_t>(n_ + kExtra), kLower);
  }
  artificial_fixed_ = false;
  recompute_rhs(b);
  for (int k = 0; k < 3; ++k) {
    artificial_sign_[k] = rhs_[k] < 0 ? -1.0 : 1.0;
    basis_[k] = n_ + k;
    status_[n_ + k] = kBasic;
  }
  refactor();  // identity up to signs: never singular
}

ThreeRowSimplex::Status ThreeRowSimplex::iterate(const double* cost, bool phase_one) {
  gain_.resize(static_cast<size_t>(n_));  // pricing scratch
  const int cap = std::max(kMinIterationCap, kIterationsPerColumn * (n_ + kExtra));
  int degenerate_run = 0;
  for (int it = 0; it < cap; ++it) {
    // Duals pi = B^-T c_B.
    Eigen::Vector3d cb;
    for (int k = 0; k < 3; ++k) cb[k] = cost_of(basis_[k], cost, phase_one);
    const Eigen::Vector3d pi = binv_.transpose() * cb;
    duals_ = pi;
    const bool bland = degenerate_run >= kDegenerateLimit;

    // Pricing: d_j = c_j - pi . a_j, on raw arrays for the n real columns
    // (the hot loop), then the three artificials.
    int enter = -1;
    double best = 0.0;
    const double p0 = pi[0], p1 = pi[1], p2 = pi[2];
    const double* x = cols_.x;
    const double* y = cols_.y;
    const double* up = cols_.upper;
    const int8_t* st = status_.data();
    static_assert(kLower == 0 && kUpper == 1 && kBasic == 2, "price_columns' status codes");
    const double top = price_columns(cost, x, y, up, st, n_, p0, p1, p2, phase_one, gain_.data());
    if (bland) {
      // Bland: the first column that improves (basic and fixed columns have gain 0).
      const auto first = std::find_if(gain_.begin(), gain_.end(), [](double g) { return g > kOptimalityTolerance; });
      if (first != gain_.end()) {
        best = *first;
        enter = static_cast<int>(first - gain_.begin());
      }
    } else if (top > kOptimalityTolerance) {
      // Dantzig: the first column attaining the largest gain.
      best = top;
      enter = static_cast<int>(std::find(gain_.begin(), gain_.end(), top) - gain_.begin());
    }
    for (int j = n_; j < n_ + kExtra && !(bland && enter >= 0); ++j) {
      const int8_t s = st[j];
      if (s == kBasic || !(upper(j) > 0.0)) continue;
      const double d = cost_of(j, cost, phase_one) - pi.dot(column(j));
      const double gain = (s == kLower) ? -d : d;
      if (gain > kOptimalityTolerance && (bland ? enter < 0 : gain > best)) {
        best = gain;
        enter = j;
      }
    }
    if (enter < 0) return Status::Optimal;
    ++iterations_;

    // Ratio test along x_B(t) = x_B - sigma t w.
    const Eigen::Vector3d w = binv_ * column(enter);
    const double sigma = status_[enter] == kLower ? 1.0 : -1.0;
    double t = upper(enter);  // bound flip
    int leave = -1;
    bool leave_to_upper = false;
    double leave_pivot = 0.0;
    const double wscale = std::max(1.0, w.cwiseAbs().maxCoeff());
    for (int k = 0; k < 3; ++k) {
      const double delta = sigma * w[k];
      if (std::abs(delta) <= kPivotTolerance * wscale) continue;
      const int col = basis_[k];
      double ratio;
      bool to_upper;
      if (delta > 0) {
        ratio = std::max(xb_[k], 0.0) / delta;
        to_upper = false;
      } else {
        const double u = upper(col);
        if (!std::isfinite(u)) continue;
        ratio = std::max(u - xb_[k], 0.0) / -delta;
        to_upper = true;
      }
      // Strictly smaller ratio wins; on a tie (within kDegenerateStep) a basis
      // change beats a bound flip, then the larger pivot (Bland: smaller index).
      bool take = false;
      if (ratio < t - kDegenerateStep)
        take = true;
      else if (ratio <= t + kDegenerateStep)
        take = leave < 0 || (bland ? col < basis_[leave] : std::abs(delta) > leave_pivot);
      if (take) {
        t = std::min(t, ratio);
        leave = k;
        leave_to_upper = to_upper;
        leave_pivot = std::abs(delta);
      }
    }
    if (!std::isfinite(t)) return Status::IterationLimit;  // unbounded: impossible with p in a simplex
    degenerate_run = t <= kDegenerateStep ? degenerate_run + 1 : 0;

    const Eigen::Vector3d a_enter = column(enter);
    if (leave < 0) {
      // Bound flip: the entering column moves to its other bound, basis unchanged.
      flip_bound(enter);
      xb_ = binv_ * rhs_;
      // Batched bound flips: the basis (so pi and every reduced cost) is
      // unchanged, so in the same O(n) pass flip every other improving column
      // whose full flip keeps the basic variables within their bounds. Each is
      // a valid improving simplex step; in class K_f many capped columns
      // change sides between neighbouring omegas.
      for (int j = 0; j < n_; ++j) {
        const int8_t s = status_[j];
        if (s == kBasic || j == enter) continue;
        const double u = cols_.upper[j];
        if (!(u > 0.0) || !std::isfinite(u)) continue;
        const Eigen::Vector3d a = column(j);
        const double d = cost_of(j, cost, phase_one) - pi.dot(a);
        const double gain = (s == kLower) ? -d : d;
        if (!(gain > kOptimalityTolerance)) continue;
        const double sj = s == kLower ? 1.0 : -1.0;
        const Eigen::Vector3d next = xb_ - sj * u * (binv_ * a);
        bool fits = true;
        for (int k = 0; k < 3 && fits; ++k)
          fits = next[k] >= -kFeasibilityTolerance && next[k] <= upper(basis_[k]) + kFeasibilityTolerance;
        if (!fits) continue;
        status_[j] = s == kLower ? kUpper : kLower;
        rhs_ -= sj * u * a;
        xb_ = next;
        ++iterations_;
      }
      continue;
    }
    const int out = basis_[leave];
    if (status_[enter] == kUpper) rhs_ += upper(enter) * a_enter;
    status_[enter] = kBasic;
    basis_[leave] = enter;
    status_[out] = leave_to_upper ? kUpper : kLower;
    if (leave_to_upper) rhs_ -= upper(out) * column(out);
    if (!refactor()) return Status::IterationLimit;  // cannot happen with the pivot tolerance
  }
  return Status::IterationLimit;
}

void ThreeRowSimplex::finish(const double* cost) {
  support_.clear();
  objective_ = 0.0;
  for (int k = 0; k < 3; ++k) {
    const int j = basis_[k];
    if (j >= n_) continue;
    const double v = std::max(xb_[k], 0.0);
    if (v > 0) support_.push_back({j, v});
    objective_ += cost[j] * v;
  }
  const double* up = cols_.upper;
  const int8_t* st = status_.data();
  if (!used_dual_) {
    // Primal path: few columns at a cap (none in the unbounded classes).
    for (int j = 0; j < n_; ++j)
      if (st[j] == kUpper && up[j] > 0) {
        support_.push_back({j, up[j]});
        objective_ += cost[j] * up[j];
      }
    return;
  }
  // Dual path (boxed): hundreds of capped columns, which ones is data
  // dependent, so branch-free: every column is written, the count advances
  // only for capped ones, and an uncapped column adds an exact 0.
  size_t count = support_.size();
  support_.resize(count + static_cast<size_t>(n_));
  Entry* out = support_.data();
  for (int j = 0; j < n_; ++j) {
    const bool capped = (st[j] == kUpper) & (up[j] > 0);
    out[count] = {j, up[j]};
    count += capped ? 1 : 0;
    objective_ += capped ? cost[j] * up[j] : 0.0;
  }
  support_.resize(count);
}

bool ThreeRowSimplex::boxed() const {
  // In blocks of 64: the unbounded classes answer at the first block, and
  // the block loop vectorises for the boxed ones.
  const double* up = cols_.upper;
  for (int start = 0; start < cols_.n; start += 64) {
    const int end = std::min(cols_.n, start + 64);
    bool open = false;
    for (int j = start; j < end; ++j) open |= (up[j] > 0.0) & (up[j] == kInf);
    if (open) return false;
  }
  return true;
}

// Selection instead of sorting: the breakpoints are partitioned around a
// pivot ratio (expected O(k) in all, like quickselect); a block of smaller
// ratios whose weights the slope covers is passed whole, otherwise the search
// continues inside it. On success candidates_[0, turn) are the passed columns
// and candidates_[chosen] enters; `residual` is the slope left after passing
// candidates_[0, turn] (> 0 only when a complete set was passed whole: the
// row is infeasible). Among the breakpoints tied with the turning one (within
// kDegenerateStep), the largest pivot is chosen. A partial set (the
// candidates with ratio <= threshold + kDegenerateStep) fails when the slope
// outlasts it or the turn's ratio exceeds `threshold` (its tie window could
// then reach a ratio left out).
bool ThreeRowSimplex::pass_breakpoints(double slope, size_t count, bool complete, double threshold, size_t& turn,
                                       size_t& chosen, double& residual) {
  auto& c = candidates_;
  auto at = [&c](size_t i) { return c.begin() + static_cast<long>(i); };
  size_t lo = 0, hi = count;
  while (hi - lo > 16) {
    const double a = c[lo].ratio, m = c[lo + (hi - lo) / 2].ratio, z = c[hi - 1].ratio;
    const double pivot = std::max(std::min(a, m), std::min(std::max(a, m), z));  // median of three
    size_t split = static_cast<size_t>(
        std::partition(at(lo), at(hi), [pivot](const Candidate& v) { return v.ratio < pivot; }) - c.begin());
    if (split == lo) {
      // The pivot is the smallest ratio: split off the block equal to it instead.
      split = static_cast<size_t>(
          std::partition(at(lo), at(hi), [pivot](const Candidate& v) { return v.ratio <= pivot; }) - c.begin());
      if (split == hi) break;  // all equal: scan them below
    }
    double w = 0.0;
    for (size_t i = lo; i < split; ++i) w += c[i].weight;
    if (slope - w > 0.0) {
      slope -= w;  // the whole block is passed
      lo = split;
    } else {
      hi = split;  // the turn is inside the block
    }
  }
  std::sort(at(lo), at(hi), [](const Candidate& v, const Candidate& u) { return v.ratio < u.ratio; });
  for (size_t i = lo; i < hi; ++i) {
    if (slope - c[i].weight > 0.0 && (i + 1 < count || !complete)) {
      slope -= c[i].weight;
      continue;
    }
    if (!complete && !(c[i].ratio <= threshold)) return false;
    turn = i;
    chosen = i;
    for (size_t k = i + 1; k < hi && c[k].ratio <= c[i].ratio + kDegenerateStep; ++k)
      if (c[k].pivot > c[chosen].pivot) chosen = k;
    residual = slope - c[i].weight;
    return true;
  }
  return false;  // a partial set passed whole (a complete one always turns)
}

bool ThreeRowSimplex::crash_basis(const double* cost, const Eigen::Vector3d& b) {
  // The weighted selection of the ratio test, on the costs: the turn is the
  // column at which the cheapest caps first reach b0.
  if (!(b[0] > 0.0)) return false;
  const double* up = cols_.upper;
  Candidate* slot = candidates_.data();
  size_t count = 0;
  for (int j = 0; j < n_; ++j) {
    slot[count] = {cost[j], up[j], 1.0, j};
    count += up[j] > 0.0 ? 1 : 0;
  }
  size_t turn = 0, chosen = 0;
  double residual = 0.0;
  if (count == 0 || !pass_breakpoints(b[0], count, true, kInf, turn, chosen, residual) || residual > 0.0)
    return false;  // the caps cannot hold b0: the artificial basis, and the primal path decides
  const int q = candidates_[turn].column;
  status_[n_] = kLower;  // the row-0 artificial leaves (fixed at 0)
  status_[q] = kBasic;
  basis_[0] = q;
  return true;
}

size_t ThreeRowSimplex::gather_candidates(double threshold, const Candidate* extra, size_t extras) {
  // Indices first (branch-free: every column writes its slot, the count
  // advances only for candidates with d_j <= limit |alpha_j|), then the few
  // candidates themselves, their ratio divided out. The limit lies above the
  // threshold by two tie windows and a relative margin far above the
  // rounding of the comparison, so every ratio a turn at or below the
  // threshold can see in its tie window is gathered.
  const double limit = threshold * (1.0 + kLimitMargin) + 2.0 * kDegenerateStep;
  const double* num = numerator_.data();
  const double* piv = pivot_.data();
  int* index = index_.data();
  size_t picked = 0;
  for (int j = 0; j < n_; ++j) {
    index[picked] = j;
    picked += (num[j] <= limit * piv[j]) & (num[j] < kInf) ? 1 : 0;  // +inf: not a candidate, whatever the limit
  }
  const double* up = cols_.upper;
  Candidate* slot = candidates_.data();
  for (size_t k = 0; k < picked; ++k) {
    const int j = index[k];
    slot[k] = {num[j] / piv[j], piv[j] * up[j], piv[j], j};
  }
  size_t count = picked;
  for (size_t k = 0; k < extras; ++k)
    if (extra[k].ratio <= limit) slot[count++] = extra[k];
  return count;
}

double ThreeRowSimplex::turn_threshold(double slope, const Candidate* extra, size_t extras) const {
  // A histogram of every kSampleStride-th column's weight (times the stride),
  // plus the extras: an estimate of where the turn is, and only that. The
  // ratio test checks that the slope does not outlast the candidates at or
  // below the threshold, and takes every candidate when it does.
  double h[kRatioBuckets] = {};
  const double* num = numerator_.data();
  const double* piv = pivot_.data();
  const double* up = cols_.upper;
  for (int j = 0; j < n_; j += kSampleStride)  // non-candidates (+inf, or NaN at a zero pivot): the top bucket
    h[ratio_bucket(num[j] / piv[j])] += kSampleStride * piv[j] * up[j];
  for (size_t k = 0; k < extras; ++k) h[ratio_bucket(extra[k].ratio)] += extra[k].weight;
  const double need = slope * kSampleSafety;
  double sum = 0.0;
  for (int bucket = 0; bucket + 1 < kRatioBuckets; ++bucket) {
    sum += h[bucket];
    if (sum > need) return std::ldexp(1.0, bucket + kRatioExponentFloor - 1023 + 1);  // the bucket's upper end
  }
  return kInf;  // the turn is in the open top bucket (or the slope outlasts every candidate)
}

ThreeRowSimplex::Status ThreeRowSimplex::solve_dual(const double* cost, const Eigen::Vector3d& b) {
  const int total = cols_.n + kExtra;
  const bool warm = basis_valid_ && n_ == cols_.n && static_cast<int>(status_.size()) == total;
  n_ = cols_.n;
  if (!warm) {
    // Cold: the artificial basis B = I, then the crash basis when the caps
    // can hold b0 (see the header). The artificials are fixed at 0 on this
    // path, so they are primal infeasible until the dual pivots drive them out.
    status_.assign(static_cast<size_t>(total), kLower);
    for (int k = 0; k < 3; ++k) {
      basis_[k] = n_ + k;
      status_[n_ + k] = kBasic;
      artificial_sign_[k] = 1.0;
    }
  }
  warm_started_ = warm;
  artificial_fixed_ = true;
  candidates_.resize(static_cast<size_t>(total));
  if (!warm) crash_basis(cost, b);
  numerator_.resize(static_cast<size_t>(n_));
  pivot_.resize(static_cast<size_t>(n_));
  index_.resize(static_cast<size_t>(n_));
  const double* x = cols_.x;
  const double* y = cols_.y;
  const double* up = cols_.upper;
  int8_t* st = status_.data();
  auto duals_of_basis = [&]() {
    Eigen::Vector3d cb;
    for (int k = 0; k < 3; ++k) cb[k] = basis_[k] < n_ ? cost[basis_[k]] : 0.0;
    return Eigen::Vector3d(binv_.transpose() * cb);
  };
  if (!refactor()) return Status::IterationLimit;
  Eigen::Vector3d pi = duals_of_basis();
  {
    // Every nonbasic column at the bound its reduced cost asks for (ties keep
    // their bound): the basis is dual feasible by construction. Branch-free:
    // which side of the band d_j falls on is data dependent.
    const double p0 = pi[0], p1 = pi[1], p2 = pi[2];
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;  // sum of u_j a_j over the columns at their cap
    for (int j = 0; j < n_; ++j) {
      const int8_t old = st[j];
      const double d = cost[j] - (p0 + p1 * x[j] + p2 * y[j]);
      const double u = up[j];
      const int8_t lower = kLower, capped = kUpper, basic = kBasic;
      int8_t next = d < -kOptimalityTolerance ? capped : (d > kOptimalityTolerance ? lower : old);
      next = u > 0.0 ? next : lower;
      next = old == basic ? basic : next;
      st[j] = next;
      const double at_cap = next == kUpper ? u : 0.0;
      s0 += at_cap;
      s1 += at_cap * x[j];
      s2 += at_cap * y[j];
    }
    rhs_ = b + Eigen::Vector3d(-s0, cols_.range_x - s1, cols_.range_y - s2);
    for (int j = n_; j < total; ++j) {
      if (st[j] == kBasic) continue;
      const Eigen::Vector3d a = column(j);
      const double d = -pi.dot(a);
      if (!(upper(j) > 0.0))
        st[j] = kLower;
      else if (d < -kOptimalityTolerance)
        st[j] = kUpper;
      else if (d > kOptimalityTolerance)
        st[j] = kLower;
      if (st[j] == kUpper) rhs_ -= upper(j) * a;
    }
    xb_ = binv_ * rhs_;
  }
  for (int it = 0; it < kDualIterationCap; ++it) {
    // Leaving row: the largest primal infeasibility.
    int r = -1;
    double delta = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double below = -xb_[k];
      const double above = xb_[k] - upper(basis_[k]);
      if (below > kFeasibilityTolerance && below > std::abs(delta)) {
        r = k;
        delta = -below;
      } else if (above > kFeasibilityTolerance && above > std::abs(delta)) {
        r = k;
        delta = above;
      }
    }
    if (r < 0) {
      duals_ = pi;
      return Status::Optimal;
    }
    ++iterations_;
    // One pass: reduced costs d_j from the current duals and the pivot row
    // alpha_j; candidates are the columns whose move reduces |delta|.
    // Branch-free append: every column is written, the count advances only
    // for candidates (about half the columns qualify, unpredictably).
    const Eigen::RowVector3d row = binv_.row(r);
    const double pivot_floor = kPivotTolerance * std::max(1.0, row.cwiseAbs().maxCoeff());
    const double r0 = row[0], r1 = row[1], r2 = row[2];
    const double p0 = pi[0], p1 = pi[1], p2 = pi[2];
    const double toward = delta < 0 ? -1.0 : 1.0;  // sign of alpha that helps a column at 0
    dual_candidates(cost, x, y, up, st, n_, r0, r1, r2, p0, p1, p2, toward, pivot_floor, numerator_.data(),
                    pivot_.data());
    // The slacks of ranged rows (the artificials are fixed at 0 here).
    Candidate extra[kExtra];
    size_t extras = 0;
    for (int j = n_; j < total; ++j) {
      const int8_t s = st[j];
      const double u = upper(j);
      if (s == kBasic || !(u > 0.0)) continue;
      const Eigen::Vector3d col = column(j);
      const double alpha = row.dot(col);
      const double side = s == kLower ? toward : -toward;
      if (!(alpha * side > 0.0) || std::abs(alpha) <= pivot_floor) continue;
      const double d = std::max(s == kLower ? -pi.dot(col) : pi.dot(col), 0.0);
      extra[extras++] = {d / std::abs(alpha), std::abs(alpha) * u, std::abs(alpha), j};
    }
    // Bound-flipping ratio test: candidates [0, turn) are passed and flip to
    // their other bound; `chosen` enters. First over the candidates up to the
    // histogram's bucket of the turn, over all of them if that fails.
    const double slope = std::abs(delta);
    const double threshold = turn_threshold(slope, extra, extras);
    size_t count = gather_candidates(threshold, extra, extras);
    const bool complete = threshold == kInf;
    size_t turn = 0, chosen = 0;
    double residual = 0.0;
    bool found = count > 0 && pass_breakpoints(slope, count, complete, threshold, turn, chosen, residual);
    ++ratio_tests_;
    if (complete) ++full_ratio_tests_;
    if (!found && !complete) {
      ++full_ratio_tests_;
      count = gather_candidates(kInf, extra, extras);
      found = count > 0 && pass_breakpoints(slope, count, true, kInf, turn, chosen, residual);
    }
    if (!found) return Status::IterationLimit;  // no candidate: infeasible, the primal phase 1 decides
    if (residual > kFeasibilityTolerance) return Status::IterationLimit;  // all passed: infeasible
    flip_passed(turn);
    const int q = candidates_[chosen].column;
    const int out = basis_[r];
    if (st[q] == kUpper) rhs_ += upper(q) * column(q);
    st[q] = kBasic;
    basis_[r] = q;
    st[out] = delta < 0 || !(upper(out) > 0.0) ? kLower : kUpper;
    if (st[out] == kUpper) rhs_ -= upper(out) * column(out);
    if (!refactor()) return Status::IterationLimit;  // xb_ = B^-1 rhs_ as well
    pi = duals_of_basis();
  }
  return Status::IterationLimit;
}

ThreeRowSimplex::Status ThreeRowSimplex::solve(const Columns& columns, const double* cost,
                                               const Eigen::Vector3d& b) {
  cols_ = columns;
  iterations_ = 0;
  ratio_tests_ = full_ratio_tests_ = 0;
  warm_started_ = false;
  used_dual_ = false;
  if (!(columns.range_x >= 0.0) || !(columns.range_y >= 0.0) || !std::isfinite(columns.range_x) ||
      !std::isfinite(columns.range_y))
    return Status::Infeasible;  // a row range must be finite and >= 0
  if (method_ == Method::Automatic && boxed()) {
    if (solve_dual(cost, b) == Status::Optimal) {
      used_dual_ = true;
      basis_valid_ = true;
      finish(cost);
      return Status::Optimal;
    }
    // Suspected infeasibility, a singular basis or the cap: the primal path
    // decides, cold, keeping the dual's bound pattern as its start.
    warm_started_ = false;
    return solve_primal_cold(cost, b, /*keep_bounds=*/true);
  }
  if (basis_valid_ && n_ == columns.n) {
    // Reuse the basis if it is still primal feasible for the new columns and bounds.
    bool ok = true;
    for (int j = 0; j < n_ && ok; ++j)
      if (status_[j] == kUpper && !std::isfinite(cols_.upper[j])) ok = false;
    if (ok) {
      recompute_rhs(b);
      ok = refactor();
    }
    for (int k = 0; k < 3 && ok; ++k) {
      const double u = upper(basis_[k]);
      ok = xb_[k] >= -kFeasibilityTolerance && xb_[k] <= u + kFeasibilityTolerance;
    }
    warm_started_ = ok;
  }
  if (!warm_started_) return solve_primal_cold(cost, b, basis_valid_ && n_ == columns.n);
  const Status s2 = iterate(cost, /*phase_one=*/false);
  basis_valid_ = (s2 == Status::Optimal);
  if (s2 == Status::Optimal) finish(cost);
  return s2;
}

ThreeRowSimplex::Status ThreeRowSimplex::solve_primal_cold(const double* cost, const Eigen::Vector3d& b,
                                                           bool keep_bounds) {
  n_ = cols_.n;
  cold_start(b, keep_bounds);
  const Status s1 = iterate(cost, /*phase_one=*/true);
  if (s1 != Status::Optimal) {
    basis_valid_ = false;
    return s1;
  }
  double infeasibility = 0.0;
  for (int k = 0; k < 3; ++k)
    if (is_artificial(basis_[k])) infeasibility += std::max(xb_[k], 0.0);
  if (infeasibility > kFeasibilityTolerance) {
    basis_valid_ = false;
    return Status::Infeasible;
  }
  artificial_fixed_ = true;
  // Drive zero-level artificials out where a column can replace them.
  for (int k = 0; k < 3; ++k) {
    if (!is_artificial(basis_[k])) continue;
    const Eigen::RowVector3d row = binv_.row(k);
    int best = -1;
    double best_abs = kPivotTolerance;
    for (int j = 0; j < n_; ++j) {
      if (status_[j] != kLower || cols_.upper[j] <= 0) continue;
      const double v = std::abs(row.dot(column(j)));
      if (v > best_abs) {
        best_abs = v;
        best = j;
      }
    }
    if (best < 0) continue;  // redundant row: the artificial stays, fixed at 0
    const int out = basis_[k];
    basis_[k] = best;
    status_[best] = kBasic;
    status_[out] = kLower;
    if (!refactor()) {
      basis_[k] = out;
      status_[out] = kBasic;
      status_[best] = kLower;
      refactor();
    }
  }
  const Status s2 = iterate(cost, /*phase_one=*/false);
  basis_valid_ = (s2 == Status::Optimal);
  if (s2 == Status::Optimal) finish(cost);
  return s2;
}

}  // namespace pullbounds::solve
