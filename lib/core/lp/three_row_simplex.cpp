#include "lp/three_row_simplex.h"

#include "lp/three_row_detail.h"
#include "lp/three_row_kernels.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace pullbounds::solve {
using namespace simplex_kernels;
using namespace simplex_detail;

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
    at_cap_[static_cast<size_t>(j)] = m > 0.0 ? u : 0.0;
    s0 += m;
    s1 += m * cols_.x[j];
    s2 += m * cols_.y[j];
  }
  rhs_ -= Eigen::Vector3d(s0, s1, s2);
}

bool ThreeRowSimplex::any_real_at_upper() const {
  // An integer OR over the statuses (vectorises); skips the floating-point
  // loops that would add nothing, without changing their order where they run.
  int any = 0;
  const int8_t* st = status_.data();
  for (int j = 0; j < n_; ++j) any |= st[j] == kUpper;
  return any != 0;
}

void ThreeRowSimplex::recompute_rhs(const Eigen::Vector3d& b) {
  // Ranged rows: row_k . p + s_k = b_k + r_k with s_k in [0, 2 r_k].
  rhs_ = b + Eigen::Vector3d(0.0, cols_.range_x, cols_.range_y);
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  if (any_real_at_upper())  // the unbounded classes: never; the sums below would be 0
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
  at_cap_current_ = false;  // the statuses are set here alone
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

// Pricing: d_j = c_j - pi . a_j, on raw arrays for the n real columns (the
// hot loop, price_columns), then the three artificials and two slacks. Bland:
// the first improving column; else Dantzig: the first attaining the largest
// gain. Columns in `excluded` are skipped. -1 when none improves.
int ThreeRowSimplex::price_entering(const double* cost, bool phase_one, const Eigen::Vector3d& pi, bool bland,
                                    const std::vector<int>& excluded) {
  int enter = -1;
  double best = 0.0;
  const int8_t* st = status_.data();
  static_assert(kLower == 0 && kUpper == 1 && kBasic == 2, "price_columns' status codes");
  double top = price_columns(cost, cols_.x, cols_.y, cols_.upper, st, n_, pi[0], pi[1], pi[2], phase_one, gain_.data());
  if (!excluded.empty()) {
    for (int j : excluded)
      if (j < n_) gain_[static_cast<size_t>(j)] = 0.0;
    top = *std::max_element(gain_.begin(), gain_.end());
  }
  if (bland) {
    // Bland: the first column that improves (basic and fixed columns have gain 0).
    const auto first = std::find_if(gain_.begin(), gain_.end(), [](double g) { return g > kOptimalityTolerance; });
    if (first != gain_.end()) {
      best = *first;
      enter = static_cast<int>(first - gain_.begin());
    }
  } else if (top > kOptimalityTolerance) {
    best = top;
    enter = static_cast<int>(std::find(gain_.begin(), gain_.end(), top) - gain_.begin());
  }
  for (int j = n_; j < n_ + kExtra && !(bland && enter >= 0); ++j) {
    const int8_t s = st[j];
    if (s == kBasic || !(upper(j) > 0.0)) continue;
    if (!excluded.empty() && std::find(excluded.begin(), excluded.end(), j) != excluded.end()) continue;
    const double d = cost_of(j, cost, phase_one) - pi.dot(column(j));
    const double gain = (s == kLower) ? -d : d;
    if (gain > kOptimalityTolerance && (bland ? enter < 0 : gain > best)) {
      best = gain;
      enter = j;
    }
  }
  return enter;
}

// Ratio test along x_B(t) = x_B - sigma t w: the step t (the entering
// column's own bound when no basic variable blocks first: a bound flip,
// leave = -1) and the leaving row. Strictly smaller ratio wins; on a tie
// (within kDegenerateStep) a basis change beats a bound flip, then the larger
// pivot (Bland: the smaller column index).
ThreeRowSimplex::PrimalStep ThreeRowSimplex::primal_ratio_test(int enter, const Eigen::Vector3d& w, double sigma,
                                                              bool bland) const {
  PrimalStep step;
  step.t = upper(enter);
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
    bool take = false;
    if (ratio < step.t - kDegenerateStep)
      take = true;
    else if (ratio <= step.t + kDegenerateStep)
      take = step.leave < 0 || (bland ? col < basis_[step.leave] : std::abs(delta) > leave_pivot);
    if (take) {
      step.t = std::min(step.t, ratio);
      step.leave = k;
      step.to_upper = to_upper;
      leave_pivot = std::abs(delta);
    }
  }
  return step;
}

// A bound flip of `enter` (the basis unchanged), then, in the same O(n)
// pass, every other improving column whose full flip keeps the basic
// variables within their bounds: pi and every reduced cost are unchanged, so
// each is a valid improving simplex step (in class K_f many capped columns
// change sides between neighbouring omegas).
void ThreeRowSimplex::flip_bounds_batched(const double* cost, bool phase_one, const Eigen::Vector3d& pi, int enter) {
  flip_bound(enter);
  xb_ = binv_ * rhs_;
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
}

// `enter` replaces basis row `row`, the leaving column going to its upper
// bound when `to_upper`; false (and everything restored) when the new basis
// is singular. Fail: the restored basis could not be factored again.
ThreeRowSimplex::PivotOutcome ThreeRowSimplex::try_pivot(int enter, int row, bool to_upper) {
  const int out = basis_[row];
  const int8_t enter_status = status_[enter];
  const Eigen::Vector3d rhs_before = rhs_;
  if (status_[enter] == kUpper) rhs_ += upper(enter) * column(enter);
  status_[enter] = kBasic;
  basis_[row] = enter;
  status_[out] = to_upper ? kUpper : kLower;
  if (to_upper) rhs_ -= upper(out) * column(out);
  if (refactor()) return PivotOutcome::Done;
  basis_[row] = out;
  status_[out] = kBasic;
  status_[enter] = enter_status;
  rhs_ = rhs_before;
  return refactor() ? PivotOutcome::Singular : PivotOutcome::Fail;
}

// The pivot passed the pivot tolerance but the new basis is singular (its
// determinant is the old one times the pivot: three nearly collinear points,
// e.g. on the edge that holds a CoP on the outline, where the degenerate
// third basic column is the one the ratio test removes). The other rows as
// the leaving one, largest pivot first, where the step keeps every basic
// variable within the feasibility tolerance of its bounds (a Harris-style
// choice, made only here).
ThreeRowSimplex::PivotOutcome ThreeRowSimplex::pivot_other_row(int enter, int leave, const Eigen::Vector3d& w,
                                                               double sigma) {
  const double wscale = std::max(1.0, w.cwiseAbs().maxCoeff());
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int p, int q) { return std::abs(w[p]) > std::abs(w[q]); });
  for (int k : order) {
    if (k == leave) continue;
    const double delta = sigma * w[k];
    if (std::abs(delta) <= kPivotTolerance * wscale) continue;
    const int col = basis_[k];
    double ratio;
    bool to_upper = false;
    if (delta > 0) {
      ratio = std::max(xb_[k], 0.0) / delta;
    } else {
      const double u = upper(col);
      if (!std::isfinite(u)) continue;
      ratio = std::max(u - xb_[k], 0.0) / -delta;
      to_upper = true;
    }
    if (!(ratio <= upper(enter))) continue;  // the entering column's own bound comes first
    const Eigen::Vector3d next = xb_ - sigma * ratio * w;
    bool fits = true;
    for (int r = 0; r < 3 && fits; ++r)
      fits = r == k || (next[r] >= -kFeasibilityTolerance && next[r] <= upper(basis_[r]) + kFeasibilityTolerance);
    if (!fits) continue;
    const PivotOutcome o = try_pivot(enter, k, to_upper);
    if (o != PivotOutcome::Singular) return o;
  }
  return PivotOutcome::Singular;
}

ThreeRowSimplex::Status ThreeRowSimplex::iterate(const double* cost, bool phase_one) {
  at_cap_current_ = false;  // primal pivots set the statuses alone
  gain_.resize(static_cast<size_t>(n_));  // pricing scratch
  const int cap = std::max(kMinIterationCap, kIterationsPerColumn * (n_ + kExtra));
  int degenerate_run = 0;
  // Entering columns whose pivot made the basis singular, for the current
  // basis only (see pivot_other_row); empty on every path that never meets one.
  std::vector<int> excluded;
  for (int it = 0; it < cap; ++it) {
    // Duals pi = B^-T c_B.
    Eigen::Vector3d cb;
    for (int k = 0; k < 3; ++k) cb[k] = cost_of(basis_[k], cost, phase_one);
    const Eigen::Vector3d pi = binv_.transpose() * cb;
    duals_ = pi;
    const bool bland = degenerate_run >= kDegenerateLimit;
    const int enter = price_entering(cost, phase_one, pi, bland, excluded);
    if (enter < 0) return excluded.empty() ? Status::Optimal : Status::IterationLimit;
    ++iterations_;

    const Eigen::Vector3d w = binv_ * column(enter);
    const double sigma = status_[enter] == kLower ? 1.0 : -1.0;
    const PrimalStep step = primal_ratio_test(enter, w, sigma, bland);
    if (!std::isfinite(step.t)) return Status::IterationLimit;  // unbounded: impossible with p in a simplex
    degenerate_run = step.t <= kDegenerateStep ? degenerate_run + 1 : 0;
    if (step.leave < 0) {
      flip_bounds_batched(cost, phase_one, pi, enter);
      continue;
    }
    PivotOutcome o = try_pivot(enter, step.leave, step.to_upper);
    // A singular new basis (undone): another leaving row; else price again
    // without this column, for this basis. A basis whose only improving
    // columns are such pivots ends the solve as the iteration limit would.
    if (o == PivotOutcome::Singular) o = pivot_other_row(enter, step.leave, w, sigma);
    if (o == PivotOutcome::Fail) return Status::IterationLimit;
    if (o == PivotOutcome::Done) {
      excluded.clear();
      continue;
    }
    excluded.push_back(enter);
    --it;  // a priced-and-undone step is not an iteration (the cap still bounds: each basis excludes each column once)
    if (excluded.size() > static_cast<size_t>(kMaxExcludedPivots)) return Status::IterationLimit;
  }
  return Status::IterationLimit;
}

void ThreeRowSimplex::finish(const double* cost, const double* second) {
  support_built_ = false;
  second_dot_ = 0.0;
  solution_dots(cost, second, objective_, second_dot_);
}

double ThreeRowSimplex::solution_dot(const double* v) const {
  double sum = 0.0, unused = 0.0;
  solution_dots(v, nullptr, sum, unused);
  return sum;
}

void ThreeRowSimplex::solution_dots(const double* v, const double* w, double& sv, double& sw) const {
  double bv = 0.0, bw = 0.0;  // the basic columns' terms
  for (int k = 0; k < 3; ++k)
    if (basis_[k] < n_) {
      const double p = std::max(xb_[k], 0.0);
      bv += v[basis_[k]] * p;
      if (w != nullptr) bw += w[basis_[k]] * p;
    }
  if (!used_dual_) {
    // Primal path: few columns at a cap (none in the unbounded classes).
    if (any_real_at_upper())
      for (int j = 0; j < n_; ++j)
        if (status_[j] == kUpper && cols_.upper[j] > 0) {
          bv += v[j] * cols_.upper[j];
          if (w != nullptr) bw += w[j] * cols_.upper[j];
        }
    sv = bv;
    sw = bw;
    return;
  }
  // Dual path: hundreds of capped columns, p_j of every nonbasic one kept in
  // at_cap_: branch-free sums in lanes (lane_dots), both in one pass.
  double lv = 0.0, lw = 0.0;
  lane_dots(v, w, at_cap_.data(), n_, lv, lw);
  sv = bv + lv;
  sw = bw + lw;
}

double ThreeRowSimplex::value(int column) const {
  if (column < 0 || column >= n_) return 0.0;
  for (int k = 0; k < 3; ++k)
    if (basis_[k] == column) return std::max(xb_[k], 0.0);
  return status_[column] == kUpper && cols_.upper[column] > 0 ? cols_.upper[column] : 0.0;
}

const std::vector<ThreeRowSimplex::Entry>& ThreeRowSimplex::support() const {
  if (support_built_) return support_;
  support_.clear();
  for (int k = 0; k < 3; ++k) {
    const int j = basis_[k];
    if (j >= n_) continue;
    const double v = std::max(xb_[k], 0.0);
    if (v > 0) support_.push_back({j, v});
  }
  for (int j = 0; j < n_; ++j)
    if (status_[j] == kUpper && cols_.upper[j] > 0) support_.push_back({j, cols_.upper[j]});
  support_built_ = true;
  return support_;
}

bool ThreeRowSimplex::boxed() const {
  if (cols_.caps != Columns::Caps::Check) return cols_.caps == Columns::Caps::Boxed;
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

// The dual start: every nonbasic column at the bound its reduced cost asks
// for (ties keep their bound), so the basis is dual feasible by
// construction; then rhs_ and xb_ for those bounds. at_cap_ holds each
// column's bound (p_j) unless the statuses were set elsewhere (a cold start,
// seed_basis, the primal path).
void ThreeRowSimplex::dual_start(const double* cost, const Eigen::Vector3d& b, bool warm, const Eigen::Vector3d& pi) {
  const int total = n_ + kExtra;
  const double* x = cols_.x;
  const double* y = cols_.y;
  const double* up = cols_.upper;
  int8_t* st = status_.data();
  if (!warm || !at_cap_current_)
    for (int j = 0; j < n_; ++j) at_cap_[static_cast<size_t>(j)] = st[j] == kUpper ? up[j] : 0.0;
  for (int k = 0; k < 3; ++k)
    if (basis_[k] < n_) at_cap_[static_cast<size_t>(basis_[k])] = 0.0;
  Eigen::Vector3d moved = assign_bounds(cost, x, y, up, n_, pi[0], pi[1], pi[2], kOptimalityTolerance, at_cap_.data());
  bool basic_moved = false;
  for (int k = 0; k < 3; ++k)
    if (basis_[k] < n_ && at_cap_[static_cast<size_t>(basis_[k])] != 0.0) {
      at_cap_[static_cast<size_t>(basis_[k])] = 0.0;  // a basic column is no bound's
      basic_moved = true;
    }
  if (basic_moved) moved = moved_mass(at_cap_.data(), x, y, n_);
  statuses_from_bounds(at_cap_.data(), n_, st);
  at_cap_current_ = true;
  rhs_ = b + Eigen::Vector3d(0.0, cols_.range_x, cols_.range_y) - moved;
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

// The leaving row of a dual iteration: the largest primal infeasibility
// (delta < 0 below 0, > 0 above the cap); -1 when the basis is feasible.
int ThreeRowSimplex::dual_leaving_row(double& delta) const {
  int r = -1;
  delta = 0.0;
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
  return r;
}

// The bound-flipping ratio test of leaving row r: reduced costs d_j from the
// duals pi and the pivot row alpha_j; candidates are the columns whose move
// reduces |delta|. Candidates [0, turn) are passed and flip to their other
// bound; `chosen` enters. First over the candidates up to the histogram's
// bucket of the turn, then a partial set 16 times further out, then all of
// them. False when there is no candidate or all are passed (infeasible: the
// primal phase 1 decides).
bool ThreeRowSimplex::dual_ratio_test(const double* cost, int r, double delta, const Eigen::Vector3d& pi, size_t& turn,
                                      size_t& chosen) {
  const int total = n_ + kExtra;
  const int8_t* st = status_.data();
  const Eigen::RowVector3d row = binv_.row(r);
  const double pivot_floor = kPivotTolerance * std::max(1.0, row.cwiseAbs().maxCoeff());
  const PivotRow pr{row[0], row[1], row[2], pi[0], pi[1], pi[2], delta < 0 ? -1.0 : 1.0, pivot_floor};
  const double toward = pr.toward;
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
  const double slope = std::abs(delta);
  const double threshold = turn_threshold(slope, pr, cost, extra, extras);
  const double limit = gather_limit(threshold);
  dual_ratios(cost, cols_.x, cols_.y, cols_.upper, at_cap_.data(), n_, pr, numerator_.data(), pivot_.data());
  for (int k = 0; k < 3; ++k)
    if (basis_[k] < n_) numerator_[static_cast<size_t>(basis_[k])] = kInf;  // basic: never a candidate
  flag_candidates(numerator_.data(), pivot_.data(), n_, limit, keep_.data());
  size_t count = gather_candidates(limit, threshold == kInf, extra, extras);
  const bool complete = threshold == kInf;
  double residual = 0.0;
  bool found = count > 0 && pass_breakpoints(slope, count, complete, threshold, turn, chosen, residual);
  ++ratio_tests_;
  if (complete) ++full_ratio_tests_;
  if (!found && !complete) {
    // The estimate was low: a second partial set, 16 times further out
    // (the flags again, from the same ratios), before every candidate.
    ++wide_ratio_tests_;
    const double wider = threshold * 16.0;
    const double wide_limit = gather_limit(wider);
    flag_candidates(numerator_.data(), pivot_.data(), n_, wide_limit, keep_.data());
    count = gather_candidates(wide_limit, false, extra, extras);
    found = count > 0 && pass_breakpoints(slope, count, false, wider, turn, chosen, residual);
  }
  if (!found && !complete) {
    ++full_ratio_tests_;
    count = gather_candidates(kInf, true, extra, extras);
    found = count > 0 && pass_breakpoints(slope, count, true, kInf, turn, chosen, residual);
  }
  return found && !(residual > kFeasibilityTolerance);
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
    at_cap_current_ = false;
  }
  warm_started_ = warm;
  artificial_fixed_ = true;
  candidates_.resize(static_cast<size_t>(total));
  if (!warm) crash_basis(cost, b);
  numerator_.resize(static_cast<size_t>(n_));
  at_cap_.resize(static_cast<size_t>(n_));
  pivot_.resize(static_cast<size_t>(n_));
  index_.resize(static_cast<size_t>(n_));
  keep_.resize(static_cast<size_t>(n_ + 8));  // padded: gather_candidates reads whole words
  std::fill(keep_.data() + n_, keep_.data() + n_ + 8, uint8_t{0});  // flag_candidates writes [0, n)
  sample_bucket_.resize(static_cast<size_t>(n_ / kSampleStride + 1 + kExtra));
  sample_weight_.resize(sample_bucket_.size());
  int8_t* st = status_.data();
  auto duals_of_basis = [&]() {
    Eigen::Vector3d cb;
    for (int k = 0; k < 3; ++k) cb[k] = basis_[k] < n_ ? cost[basis_[k]] : 0.0;
    return Eigen::Vector3d(binv_.transpose() * cb);
  };
  if (!refactor()) return Status::IterationLimit;
  Eigen::Vector3d pi = duals_of_basis();
  dual_start(cost, b, warm, pi);
  for (int it = 0; it < kDualIterationCap; ++it) {
    double delta = 0.0;
    const int r = dual_leaving_row(delta);
    if (r < 0) {
      duals_ = pi;
      return Status::Optimal;
    }
    ++iterations_;
    size_t turn = 0, chosen = 0;
    if (!dual_ratio_test(cost, r, delta, pi, turn, chosen)) return Status::IterationLimit;
    flip_passed(turn);
    const int q = candidates_[chosen].column;
    const int out = basis_[r];
    if (st[q] == kUpper) rhs_ += upper(q) * column(q);
    st[q] = kBasic;
    basis_[r] = q;
    st[out] = delta < 0 || !(upper(out) > 0.0) ? kLower : kUpper;
    if (st[out] == kUpper) rhs_ -= upper(out) * column(out);
    if (q < n_) at_cap_[static_cast<size_t>(q)] = 0.0;
    if (out < n_) at_cap_[static_cast<size_t>(out)] = st[out] == kUpper ? upper(out) : 0.0;
    if (!refactor()) return Status::IterationLimit;  // xb_ = B^-1 rhs_ as well
    pi = duals_of_basis();
  }
  return Status::IterationLimit;
}

bool ThreeRowSimplex::basis_columns(int out[3]) const {
  if (!basis_valid_) return false;
  for (int k = 0; k < 3; ++k) {
    if (basis_[k] >= n_) return false;
    out[k] = basis_[k];
  }
  return true;
}

void ThreeRowSimplex::seed_basis(int n, const int basis[3]) {
  basis_valid_ = false;
  for (int k = 0; k < 3; ++k)
    if (basis[k] < 0 || basis[k] >= n || basis[k] == basis[(k + 1) % 3]) return;  // not a basis: a cold start
  n_ = n;
  status_.assign(static_cast<size_t>(n + kExtra), kLower);
  at_cap_current_ = false;
  for (int k = 0; k < 3; ++k) {
    basis_[k] = basis[k];
    status_[basis[k]] = kBasic;
  }
  artificial_fixed_ = true;
  basis_valid_ = true;
}

ThreeRowSimplex::Status ThreeRowSimplex::solve(const Columns& columns, const double* cost,
                                               const Eigen::Vector3d& b, const double* second) {
  cols_ = columns;
  support_.clear();
  support_built_ = true;  // empty until an Optimal solve's finish()
  iterations_ = 0;
  ratio_tests_ = full_ratio_tests_ = wide_ratio_tests_ = 0;
  warm_started_ = false;
  used_dual_ = false;
  if (!(columns.range_x >= 0.0) || !(columns.range_y >= 0.0) || !std::isfinite(columns.range_x) ||
      !std::isfinite(columns.range_y))
    return Status::Infeasible;  // a row range must be finite and >= 0
  if (method_ == Method::Automatic && boxed()) {
    if (solve_dual(cost, b) == Status::Optimal) {
      used_dual_ = true;
      basis_valid_ = true;
      finish(cost, second);
      return Status::Optimal;
    }
    // Suspected infeasibility, a singular basis or the cap: the primal path
    // decides, cold, keeping the dual's bound pattern as its start.
    warm_started_ = false;
    return solve_primal_cold(cost, b, /*keep_bounds=*/true, second);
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
  if (!warm_started_) return solve_primal_cold(cost, b, basis_valid_ && n_ == columns.n, second);
  const Status s2 = iterate(cost, /*phase_one=*/false);
  basis_valid_ = (s2 == Status::Optimal);
  if (s2 == Status::Optimal) finish(cost, second);
  return s2;
}

ThreeRowSimplex::Status ThreeRowSimplex::solve_primal_cold(const double* cost, const Eigen::Vector3d& b,
                                                           bool keep_bounds, const double* second) {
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
  if (s2 == Status::Optimal) finish(cost, second);
  return s2;
}

}  // namespace pullbounds::solve
