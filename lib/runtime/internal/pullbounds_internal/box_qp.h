#pragma once
// Small box-constrained quadratic programme, the control step of
// control-limited DDP (Tassa, Mansard & Todorov, ICRA 2014, Algorithm 3):
//
//   minimise 0.5 x' H x + g' x   subject to  lower <= x <= upper
//
// by projected Newton: at each iteration the variables at a bound whose
// gradient pushes outward are clamped, a Newton step is taken on the free
// ones (Cholesky of H_ff), and an Armijo line search projects onto the box.
// Bounds may be +-inf. Fixed size n (the planner uses n = 2).

#include <Eigen/Dense>

#include <algorithm>

namespace pullbounds {

enum class BoxQpStatus {
  Converged,         // projected gradient small or no progress possible
  NotPositiveDefinite,  // H restricted to the free variables is not PD
  MaxIterations,
};

struct BoxQpOptions {
  int max_iterations = 100;
  double armijo = 0.1;     // sufficient decrease on the projected path
  int backtracks = 30;     // halvings of the step per iteration
  double tolerance = 1e-13;  // projected gradient, relative to 1 + |g|
};


namespace detail {

// Solves H_ff s = -g_f (and gives H_ff^-1) for the free set, nf <= N, with an
// explicit formula for nf <= 2 (the planner's case) and Cholesky otherwise.
// Returns false if H_ff is not positive definite.
template <class SubMat, class SubVec>
bool solve_free(const SubMat& H, const SubVec& g, SubVec& step, SubMat* inverse) {
  const auto n = H.rows();
  if (n == 1) {
    if (!(H(0, 0) > 0.0)) return false;
    step(0) = -g(0) / H(0, 0);
    if (inverse) (*inverse)(0, 0) = 1.0 / H(0, 0);
    return true;
  }
  if (n == 2) {
    const double a = H(0, 0), b = 0.5 * (H(0, 1) + H(1, 0)), d = H(1, 1);
    const double det = a * d - b * b;
    if (!(a > 0.0) || !(det > 1e-300 * std::max(1.0, a * d))) return false;
    const double i00 = d / det, i01 = -b / det, i11 = a / det;
    step(0) = -(i00 * g(0) + i01 * g(1));
    step(1) = -(i01 * g(0) + i11 * g(1));
    if (inverse) *inverse << i00, i01, i01, i11;
    return true;
  }
  Eigen::LLT<SubMat> llt(H);
  if (llt.info() != Eigen::Success) return false;
  step = -llt.solve(g);
  if (inverse) *inverse = llt.solve(SubMat::Identity(n, n));
  return true;
}

}  // namespace detail

template <int N>
struct BoxQpResult {
  BoxQpStatus status = BoxQpStatus::MaxIterations;
  Eigen::Matrix<double, N, 1> x;
  Eigen::Matrix<bool, N, 1> free;   // not clamped at the solution
  Eigen::Matrix<double, N, N> hff_inverse = Eigen::Matrix<double, N, N>::Zero();  // on free rows/cols, 0 elsewhere
  int iterations = 0;
};

template <int N>
BoxQpResult<N> solve_box_qp(const Eigen::Matrix<double, N, N>& H, const Eigen::Matrix<double, N, 1>& g,
                            const Eigen::Matrix<double, N, 1>& lower, const Eigen::Matrix<double, N, 1>& upper,
                            const Eigen::Matrix<double, N, 1>& x0, const BoxQpOptions& options = {}) {
  using Vec = Eigen::Matrix<double, N, 1>;
  // Free-set sized, no heap: at most N x N.
  using SubMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
  using SubVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1>;
  // The free sub-problem at x: a variable is clamped when it sits at a bound
  // with the gradient pushing out of the box; H and the gradient restricted
  // to the others.
  struct Free {
    Vec gradient;  // of the whole objective at x
    Eigen::Matrix<bool, N, 1> mask;
    int n = 0;
    SubMat H;
    SubVec grad;
  };
  auto free_at = [&](const Vec& x) {
    Free f;
    f.gradient = g + H * x;
    const Vec& grad = f.gradient;
    for (int i = 0; i < N; ++i) {
      f.mask[i] = !((x[i] <= lower[i] && grad[i] > 0.0) || (x[i] >= upper[i] && grad[i] < 0.0));
      f.n += f.mask[i] ? 1 : 0;
    }
    f.H.resize(f.n, f.n);
    f.grad.resize(f.n);
    for (int i = 0, a = 0; i < N; ++i) {
      if (!f.mask[i]) continue;
      f.grad[a] = grad[i];
      for (int j = 0, b = 0; j < N; ++j)
        if (f.mask[j]) f.H(a, b++) = H(i, j);
      ++a;
    }
    return f;
  };
  BoxQpResult<N> r;
  Vec x = x0.cwiseMax(lower).cwiseMin(upper);
  auto value = [&](const Vec& v) { return 0.5 * v.dot(H * v) + g.dot(v); };
  double f = value(x);
  for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
    const Free fr = free_at(x);
    const Vec& grad = fr.gradient;
    SubVec stepf(fr.n);
    if (fr.n > 0 && !detail::solve_free(fr.H, fr.grad, stepf, static_cast<SubMat*>(nullptr))) {
      r.status = BoxQpStatus::NotPositiveDefinite;
      r.x = x;
      r.free = fr.mask;
      return r;
    }
    if (fr.n == 0 || fr.grad.norm() <= options.tolerance * (1.0 + g.norm())) {
      r.status = BoxQpStatus::Converged;
      break;
    }
    Vec step = Vec::Zero();
    for (int i = 0, a = 0; i < N; ++i)
      if (fr.mask[i]) step[i] = stepf[a++];
    // Armijo line search on the projected path.
    double alpha = 1.0;
    bool moved = false;
    for (int ls = 0; ls < options.backtracks; ++ls, alpha *= 0.5) {
      const Vec xn = (x + alpha * step).cwiseMax(lower).cwiseMin(upper);
      const double fn = value(xn);
      if (fn - f <= options.armijo * grad.dot(xn - x)) {
        moved = (xn - x).norm() > 1e-15 * (1.0 + x.norm());
        x = xn;
        f = fn;
        break;
      }
    }
    if (!moved) {
      r.status = BoxQpStatus::Converged;
      break;
    }
  }
  r.x = x;
  // The inverse Hessian on the free set at the solution (feedback gains).
  const Free fr = free_at(x);
  r.free = fr.mask;
  if (fr.n > 0) {
    SubMat inv(fr.n, fr.n);
    SubVec unused(fr.n);
    if (!detail::solve_free(fr.H, fr.grad, unused, &inv)) {
      r.status = BoxQpStatus::NotPositiveDefinite;
      return r;
    }
    for (int i = 0, a = 0; i < N; ++i) {
      if (!fr.mask[i]) continue;
      for (int j = 0, b = 0; j < N; ++j)
        if (fr.mask[j]) r.hff_inverse(i, j) = inv(a, b++);
      ++a;
    }
  }
  return r;
}

}  // namespace pullbounds
