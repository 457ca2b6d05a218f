#include "pullbounds/pull_ddp.h"

#include "pullbounds_internal/box_qp.h"
#include "pullbounds_internal/option_rules.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds {

const char* to_string(DdpStatus s) {
  switch (s) {
    case DdpStatus::Converged: return "converged";
    case DdpStatus::GradientConverged: return "gradient_converged";
    case DdpStatus::MaxIterations: return "max_iterations";
    case DdpStatus::RegularizationFailed: return "regularization_failed";
  }
  return "?";
}

double pull_final_cost(const PullState& X, const Eigen::Vector4d& target, const PullCost& c, PullState* grad,
                       PullState* hess, bool majorising) {
  double total = 0.0;
  if (grad) grad->setZero();
  if (hess) hess->setZero();
  for (int j = 0; j < 4; ++j) {
    const double a = X[j] - target[j], dl = c.delta[j];
    const double r = std::sqrt(a * a + dl * dl);
    total += c.weights[j] * (r - dl);
    if (grad) (*grad)[j] = c.weights[j] * a / r;
    if (hess) (*hess)[j] = majorising ? c.weights[j] / r : c.weights[j] * dl * dl / (r * r * r);
  }
  total += c.lambda * X[4] * X[4];
  if (grad) (*grad)[4] = 2.0 * c.lambda * X[4];
  if (hess) (*hess)[4] = 2.0 * c.lambda;
  return total;
}

namespace {

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat2 = Eigen::Matrix2d;
using Mat25 = Eigen::Matrix<double, 2, 5>;

struct Rollout {
  std::vector<PullState> X;
  std::vector<PullControl> U;
  double cost = 0;
};

PullControl clamp_control(PullControl u, double d_max) {
  u[0] = std::min(std::max(u[0], 0.0), d_max);
  return u;
}

}  // namespace

std::vector<std::string> DdpOptions::validate() const {
  options::Rules r("DdpOptions");
  r.check(d_max >= 1e-6 && d_max <= 1.0, "d_max", d_max, "must be in [1e-6, 1] m");
  r.check(max_iterations >= 1 && max_iterations <= 100000, "max_iterations", max_iterations, "must be in 1..100000");
  r.check(tolerance_cost > 0.0 && tolerance_cost < 1.0, "tolerance_cost", tolerance_cost, "must be in (0, 1)");
  r.check(tolerance_gradient > 0.0 && tolerance_gradient < 1.0, "tolerance_gradient", tolerance_gradient,
          "must be in (0, 1)");
  r.check(mu_min > 0.0 && mu_min <= mu_initial, "mu_min", mu_min, "must be in (0, mu_initial]");
  r.check(mu_initial > 0.0 && mu_initial <= mu_max, "mu_initial", mu_initial, "must be in (0, mu_max]");
  r.check(mu_max <= 1e300, "mu_max", mu_max, "must be finite (<= 1e300)");
  r.check(mu_factor > 1.0 && mu_factor <= 100.0, "mu_factor", mu_factor, "must be in (1, 100]");
  r.check(gradient_mu_max > 0.0, "gradient_mu_max", gradient_mu_max, "must be > 0");
  r.check(line_search_steps >= 1 && line_search_steps <= 100, "line_search_steps", line_search_steps,
          "must be in 1..100");
  r.check(line_search_log10_step > 0.0 && line_search_log10_step <= 3.0, "line_search_log10_step",
          line_search_log10_step, "must be in (0, 3]");
  r.check(line_search_min_ratio >= 0.0 && line_search_min_ratio < 1.0, "line_search_min_ratio", line_search_min_ratio,
          "must be in [0, 1)");
  r.check(untrusted_step > 0.0 && untrusted_step <= trusted_step, "untrusted_step", untrusted_step,
          "must be in (0, trusted_step]");
  r.check(trusted_step > 0.0 && trusted_step <= 1.0, "trusted_step", trusted_step, "must be in (0, 1]");
  r.check(box_qp_max_iterations >= 1 && box_qp_max_iterations <= 10000, "box_qp_max_iterations",
          box_qp_max_iterations, "must be in 1..10000");
  r.check(box_qp_armijo > 0.0 && box_qp_armijo < 0.5, "box_qp_armijo", box_qp_armijo, "must be in (0, 0.5)");
  r.check(box_qp_backtracks >= 1 && box_qp_backtracks <= 200, "box_qp_backtracks", box_qp_backtracks,
          "must be in 1..200");
  r.check(box_qp_tolerance > 0.0 && box_qp_tolerance < 1.0, "box_qp_tolerance", box_qp_tolerance, "must be in (0, 1)");
  return r.take();
}

DdpResult solve_pull_ddp(const TabulatedCurve& upper, const TabulatedCurve& lower, const PullState& x0,
                         const Eigen::Vector4d& target, std::vector<PullControl> U0, const PullCost& cost,
                         const DdpOptions& o) {
  if (U0.empty()) throw std::invalid_argument("solve_pull_ddp: no controls");
  if (const auto broken = o.validate(); !broken.empty())
    throw std::invalid_argument("solve_pull_ddp: " + options::joined(broken));
  const BoxQpOptions qp_options{o.box_qp_max_iterations, o.box_qp_armijo, o.box_qp_backtracks, o.box_qp_tolerance};
  const size_t N = U0.size();
  auto rollout = [&](const std::vector<PullControl>& U) {
    Rollout r;
    r.X.resize(N + 1);
    r.U = U;
    r.X[0] = x0;
    for (size_t i = 0; i < N; ++i) r.X[i + 1] = pull_step(upper, lower, r.X[i], r.U[i]);
    r.cost = pull_final_cost(r.X[N], target, cost);
    return r;
  };
  for (auto& u : U0) u = clamp_control(u, o.d_max);
  Rollout cur = rollout(U0);
  DdpResult res;
  res.initial_cost = cur.cost;
  std::vector<PullStepJacobians> jac(N);
  std::vector<Eigen::Vector2d> kff(N);
  std::vector<Mat25> Kfb(N);
  double mu = o.mu_initial, dmu = 1.0;
  const double dmu0 = o.mu_factor;
  auto increase_mu = [&] {
    dmu = std::max(dmu0, dmu * dmu0);
    mu = std::max(o.mu_min, mu * dmu);
  };
  auto decrease_mu = [&] {
    dmu = std::min(1.0 / dmu0, dmu / dmu0);
    mu = mu * dmu > o.mu_min ? mu * dmu : 0.0;
  };
  const Eigen::Vector2d lo(0.0, -std::numeric_limits<double>::infinity());
  const Eigen::Vector2d hi(o.d_max, std::numeric_limits<double>::infinity());
  res.status = DdpStatus::MaxIterations;
  for (res.iterations = 0; res.iterations < o.max_iterations; ++res.iterations) {
    for (size_t i = 0; i < N; ++i) pull_step(upper, lower, cur.X[i], cur.U[i], &jac[i]);
    // Backward pass (repeated with a larger mu when a QP is not PD).
    double dV1 = 0.0, dV2 = 0.0;
    bool backward_ok = false;
    while (!backward_ok) {
      PullState Vx, hd;
      pull_final_cost(cur.X[N], target, cost, &Vx, &hd, true);
      Mat5 Vxx = hd.asDiagonal();
      dV1 = dV2 = 0.0;
      backward_ok = true;
      for (size_t ii = N; ii-- > 0;) {
        // The pull dynamics have a diagonal A = diag(1, 1, 1 + d alpha', 1 + d beta', 1)
        // (pull_step.h), so A' M A is M scaled by a a' entrywise: O(25), not O(250).
        const PullState a = jac[ii].A.diagonal();
        const auto& B = jac[ii].B;
        const PullState Qx = a.cwiseProduct(Vx);
        const Eigen::Vector2d Qu = B.transpose() * Vx;
        const Mat5 Qxx = Vxx.cwiseProduct(a * a.transpose());
        const Mat25 BtV = B.transpose() * Vxx;
        const Mat2 Quu = BtV * B;
        const Mat25 Qux = BtV * a.asDiagonal();
        const Mat2 Quu_reg = Quu + mu * Mat2::Identity();
        const Eigen::Vector2d warm = ii + 1 < N ? kff[ii + 1] : Eigen::Vector2d::Zero();
        const auto qp = solve_box_qp<2>(Quu_reg, Qu, lo - cur.U[ii], hi - cur.U[ii], warm, qp_options);
        if (qp.status == BoxQpStatus::NotPositiveDefinite) {
          backward_ok = false;
          break;
        }
        const Eigen::Vector2d k = qp.x;
        const Mat25 K = -qp.hff_inverse * Qux;  // zero rows for clamped controls
        kff[ii] = k;
        Kfb[ii] = K;
        dV1 += k.dot(Qu);
        dV2 += 0.5 * k.dot(Quu * k);
        Vx = Qx + K.transpose() * (Quu * k) + K.transpose() * Qu + Qux.transpose() * k;
        Vxx = Qxx + K.transpose() * Quu * K + K.transpose() * Qux + Qux.transpose() * K;
        Vxx = 0.5 * (Vxx + Vxx.transpose()).eval();
      }
      if (!backward_ok) {
        increase_mu();
        if (mu > o.mu_max) {
          res.status = DdpStatus::RegularizationFailed;
          res.message = "regularisation exceeded mu_max in the backward pass (no positive-definite control step)";
          break;
        }
      }
    }
    if (!backward_ok) break;
    // Gradient-based termination.
    double gnorm = 0.0;
    for (size_t i = 0; i < N; ++i)
      gnorm += std::max(std::abs(kff[i][0]) / (std::abs(cur.U[i][0]) + 1.0),
                        std::abs(kff[i][1]) / (std::abs(cur.U[i][1]) + 1.0));
    gnorm /= static_cast<double>(N);
    if (gnorm < o.tolerance_gradient && mu < o.gradient_mu_max) {
      res.status = DdpStatus::GradientConverged;
      res.message = "feed-forward step below tolerance_gradient";
      break;
    }
    // Forward pass with backtracking line search.
    bool accepted = false;
    double dcost = 0.0, accepted_alpha = 0.0;
    for (int ls = 0; ls < o.line_search_steps && !accepted; ++ls) {
      const double alpha = std::pow(10.0, -o.line_search_log10_step * ls);
      Rollout trial;
      trial.X.resize(N + 1);
      trial.U.resize(N);
      trial.X[0] = x0;
      for (size_t i = 0; i < N; ++i) {
        trial.U[i] = clamp_control(cur.U[i] + alpha * kff[i] + Kfb[i] * (trial.X[i] - cur.X[i]), o.d_max);
        trial.X[i + 1] = pull_step(upper, lower, trial.X[i], trial.U[i]);
      }
      trial.cost = pull_final_cost(trial.X[N], target, cost);
      const double expected = -alpha * (dV1 + alpha * dV2);
      const double actual = cur.cost - trial.cost;
      const double z = expected > 0.0 ? actual / expected : (actual > 0.0 ? 1.0 : -1.0);
      if (z > o.line_search_min_ratio && std::isfinite(trial.cost)) {
        dcost = actual;
        accepted_alpha = alpha;
        cur = std::move(trial);
        accepted = true;
      }
    }
    if (accepted) {
      // A full step means the local model is trusted: relax mu. A heavily
      // shortened step means it is not (a Levenberg-Marquardt reading of mu).
      if (accepted_alpha >= o.trusted_step) decrease_mu();
      else if (accepted_alpha < o.untrusted_step) increase_mu();
      // Only a near-full step says the model has nothing left to give; a tiny
      // change after a heavily shortened step is not convergence.
      if (accepted_alpha >= o.trusted_step && dcost < o.tolerance_cost * (1.0 + std::abs(cur.cost))) {
        res.status = DdpStatus::Converged;
        res.message = "relative cost change below tolerance_cost";
        ++res.iterations;
        break;
      }
    } else {
      increase_mu();
      if (mu > o.mu_max) {
        res.status = DdpStatus::RegularizationFailed;
        res.message = "line search failed with mu at mu_max";
        break;
      }
    }
  }
  if (res.status == DdpStatus::MaxIterations) res.message = "iteration limit reached";
  res.U = std::move(cur.U);
  res.X = std::move(cur.X);
  res.cost = cur.cost;
  return res;
}

}  // namespace pullbounds
