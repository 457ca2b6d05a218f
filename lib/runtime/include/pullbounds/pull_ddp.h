#pragma once
/// \file
/// Control-limited DDP (Tassa, Mansard & Todorov, ICRA 2014) for the pulling
/// problem of docs/theory.md §7: state X = (x, y, u, l, h), control U = (d, phi) with
/// 0 <= d <= d_max and phi free, first-order dynamics pull_step() on the
/// fits' conservative tables, running cost 0 and final cost
///
///   sum_j k_j L_delta_j (X_N,j - X_F,j) + lambda h_N^2,   j in (x, y, u, l),
///   L_delta(a) = sqrt(a^2 + delta^2) - delta   (pseudo-Huber),
///
/// target X_F = (x_T, y_T, theta_T, theta_T). Iterations: backward pass with
/// Gauss-Newton dynamics (second derivatives of f dropped, as iLQR) and the
/// majorising curvature of the pseudo-Huber terms (see pull_final_cost), the
/// control step from the box QP (projected Newton, internal/pullbounds_internal/box_qp.h) and feedback on
/// the free controls only; control-space regularisation mu with Tassa's
/// schedule (increase on a non-PD QP or a failed line search, decrease on
/// success); forward pass with backtracking line search over
/// alpha = 1, 10^-0.3, ..., 10^-3, accepting when the actual reduction is at
/// least 1e-4 of the expected one (every such constant is a DdpOptions field
/// below). Termination: see DdpStatus.

#include "pullbounds/pull_step.h"
#include "pullbounds/tabulated_curve.h"

#include <Eigen/Core>

#include <string>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct PullCost {
  Eigen::Vector4d weights{5000.0, 5000.0, 1000.0, 1000.0};  ///< k for x, y (1/m), u, l (1/rad)
  Eigen::Vector4d delta{0.01, 0.01, 0.02, 0.02};            ///< pseudo-Huber widths: m, m, rad, rad
  double lambda = 40.0;                                      ///< on h_N^2, 1/m^2
};

struct DdpOptions {
  double d_max = 0.01;            ///< m per step
  int max_iterations = 200;
  double tolerance_cost = 1e-6;   ///< relative cost change that counts as converged
  double tolerance_gradient = 1e-5;  ///< max_i |k_i| / (|U_i| + 1), averaged over steps
  /// Regularisation mu (Tassa's schedule): start, floor (below it mu is 0),
  /// ceiling (beyond it the solve fails), growth factor.
  double mu_initial = 1e-6, mu_min = 1e-8, mu_max = 1e10, mu_factor = 1.6;
  double gradient_mu_max = 1e-5;  ///< gradient termination only while mu is below this
  /// Line search: alpha_k = 10^(-line_search_log10_step k), k = 0..line_search_steps - 1;
  /// accepted when actual / expected reduction > line_search_min_ratio.
  int line_search_steps = 11;
  double line_search_log10_step = 0.3;
  double line_search_min_ratio = 1e-4;
  /// An accepted alpha >= trusted_step relaxes mu (and may end the solve);
  /// alpha < untrusted_step raises it.
  double trusted_step = 0.5;
  double untrusted_step = 0.1;
  /// The per-step box QP (projected Newton): iterations, its Armijo constant,
  /// backtracking halvings, and the relative projected-gradient tolerance.
  int box_qp_max_iterations = 100;
  double box_qp_armijo = 0.1;
  int box_qp_backtracks = 30;
  double box_qp_tolerance = 1e-13;
  /// Every broken rule as "DdpOptions::field = value: rule" (empty: valid);
  /// solve_pull_ddp throws std::invalid_argument with all of them.
  std::vector<std::string> validate() const;
};

enum class DdpStatus {
  Converged,             ///< relative cost change below tolerance_cost
  GradientConverged,     ///< feed-forward steps below tolerance_gradient
  MaxIterations,         ///< iteration limit (the plan is the best found)
  RegularizationFailed,  ///< mu exceeded mu_max: no descent direction
};
const char* to_string(DdpStatus status);

struct DdpResult {
  DdpStatus status = DdpStatus::MaxIterations;
  std::string message;
  /// The controls are a (converged or best-found) descent from the initial
  /// guess; false only when the regularisation failed before any step.
  bool usable() const { return status != DdpStatus::RegularizationFailed || iterations > 0; }
  std::vector<PullControl> U;  ///< N controls
  std::vector<PullState> X;    ///< N + 1 states (first-order rollout)
  double cost = 0;
  double initial_cost = 0;
  int iterations = 0;
};

/// Final cost and its gradient and Hessian (diagonal) in X. With `majorising`
/// the pseudo-Huber curvature k delta^2 / r^3 (r = sqrt(a^2 + delta^2)) is
/// replaced by k / r, the curvature of the quadratic that touches L_delta at a
/// and lies above it everywhere (L is concave in a^2): far from the target the
/// exact curvature vanishes and Newton steps explode; the majoriser's steps
/// move each residual to zero in the linear model (iteratively reweighted
/// least squares). The DDP backward pass uses the majoriser.
double pull_final_cost(const PullState& X, const Eigen::Vector4d& target_xyul, const PullCost& cost,
                       PullState* gradient = nullptr, PullState* hessian_diagonal = nullptr, bool majorising = false);

DdpResult solve_pull_ddp(const TabulatedCurve& upper, const TabulatedCurve& lower, const PullState& x0,
                         const Eigen::Vector4d& target_xyul, std::vector<PullControl> initial_controls,
                         const PullCost& cost = {}, const DdpOptions& options = {});

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
