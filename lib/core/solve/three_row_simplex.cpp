#include "solve/three_row_simplex.h"

#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace pullbounds::solve {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Iteration cap: generous multiple of the column count (simplex rarely needs more than ~3 per row).
constexpr int kIterationsPerColumn = 20;
constexpr int kMinIterationCap = 1000;
constexpr double kDegenerateStep = 1e-14;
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

void ThreeRowSimplex::recompute_rhs(const Eigen::Vector3d& b) {
  // Ranged rows: row_k . p + s_k = b_k + r_k with s_k in [0, 2 r_k].
  rhs_ = b + Eigen::Vector3d(0.0, cols_.range_x, cols_.range_y);
  for (int j = 0; j < n_; ++j)
    if (status_[j] == kUpper) rhs_ -= cols_.upper[j] * column(j);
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
    for (int j = 0; j < n_; ++j) {
      const int8_t s = st[j];
      if (s == kBasic || !(up[j] > 0.0)) continue;  // basic, or fixed at zero
      const double d = (phase_one ? 0.0 : cost[j]) - (p0 + p1 * x[j] + p2 * y[j]);
      const double gain = (s == kLower) ? -d : d;
      if (gain > kOptimalityTolerance && (bland ? enter < 0 : gain > best)) {
        best = gain;
        enter = j;
        if (bland) break;
      }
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
      const double u = upper(enter);
      if (status_[enter] == kLower) {
        status_[enter] = kUpper;
        rhs_ -= u * a_enter;
      } else {
        status_[enter] = kLower;
        rhs_ += u * a_enter;
      }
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
  for (int j = 0; j < n_; ++j)
    if (status_[j] == kUpper && cols_.upper[j] > 0) {
      support_.push_back({j, cols_.upper[j]});
      objective_ += cost[j] * cols_.upper[j];
    }
}

ThreeRowSimplex::Status ThreeRowSimplex::solve(const Columns& columns, const double* cost,
                                               const Eigen::Vector3d& b) {
  cols_ = columns;
  iterations_ = 0;
  warm_started_ = false;
  if (!(columns.range_x >= 0.0) || !(columns.range_y >= 0.0) || !std::isfinite(columns.range_x) ||
      !std::isfinite(columns.range_y))
    return Status::Infeasible;  // a row range must be finite and >= 0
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
  if (!warm_started_) {
    const bool keep = basis_valid_ && n_ == columns.n;
    n_ = columns.n;
    cold_start(b, keep);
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
  }
  const Status s2 = iterate(cost, /*phase_one=*/false);
  basis_valid_ = (s2 == Status::Optimal);
  if (s2 == Status::Optimal) finish(cost);
  return s2;
}

}  // namespace pullbounds::solve
