#include "fit/fourier_fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pullbounds::fit {
namespace {

constexpr int kMaxActiveRounds = 200;

// The basis: [1, cos rho, sin rho, ..., cos K rho, sin K rho] and, with
// kinks, |sin(rho/2)| and |cos(rho/2)| (see pullbounds/fourier.h).
struct Basis {
  int K = 0;
  bool kinks = false;
  Eigen::Index size() const { return 2 * K + 1 + (kinks ? 2 : 0); }
  Eigen::RowVectorXd row(double rho) const {
    Eigen::RowVectorXd r(size());
    r[0] = 1.0;
    for (int k = 1; k <= K; ++k) {
      r[2 * k - 1] = std::cos(k * rho);
      r[2 * k] = std::sin(k * rho);
    }
    if (kinks) {
      r[2 * K + 1] = std::abs(std::sin(0.5 * rho));
      r[2 * K + 2] = std::abs(std::cos(0.5 * rho));
    }
    return r;
  }
  Eigen::MatrixXd design(const std::vector<double>& rho) const {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(rho.size()), size());
    for (size_t i = 0; i < rho.size(); ++i) A.row(static_cast<Eigen::Index>(i)) = row(rho[i]);
    return A;
  }
  FourierSeries series(const Eigen::VectorXd& c) const {
    FourierSeries s;
    s.a.assign(static_cast<size_t>(K + 1), 0.0);
    s.b.assign(static_cast<size_t>(K + 1), 0.0);
    s.a[0] = c[0];
    for (int k = 1; k <= K; ++k) {
      s.a[k] = c[2 * k - 1];
      s.b[k] = c[2 * k];
    }
    if (kinks) {
      s.kink_zero = c[2 * K + 1];
      s.kink_pi = c[2 * K + 2];
    }
    return s;
  }
};

// min |A c - y|^2 / 2 subject to E c = e, by the KKT system
//   [G E^T; E 0] [c; lambda] = [A^T y; e],  G = A^T A;
// false if singular. lambda (if asked for) are the multipliers.
bool constrained_ls(const Eigen::MatrixXd& G, const Eigen::VectorXd& Aty, const Eigen::MatrixXd& E,
                    const Eigen::VectorXd& e, Eigen::VectorXd& c, Eigen::VectorXd* lambda = nullptr) {
  const Eigen::Index n = G.rows(), m = E.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = G;
  if (m > 0) {
    K.topRightCorner(n, m) = E.transpose();
    K.bottomLeftCorner(m, n) = E;
  }
  Eigen::VectorXd rhs(n + m);
  rhs << Aty, e;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  if (!lu.isInvertible()) return false;
  const Eigen::VectorXd sol = lu.solve(rhs);
  c = sol.head(n);
  if (lambda) *lambda = sol.tail(m);
  return sol.allFinite();
}

// Signed violation: > 0 means f is on the unsafe side of y.
double violation(double f, double y, Side side) { return side == Side::Upper ? y - f : f - y; }

struct Attempt {
  bool ok = false;
  Eigen::VectorXd c;
  int rounds = 0;
};

Attempt conservative_fit(const std::vector<double>& rho, const std::vector<double>& y,
                         const std::vector<double>& rho_check, const std::vector<double>& y_check, Side side,
                         const Basis& basis, double slack) {
  const Eigen::MatrixXd A = basis.design(rho), C = basis.design(rho_check);
  const Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  const Eigen::VectorXd yc =
      Eigen::Map<const Eigen::VectorXd>(y_check.data(), static_cast<Eigen::Index>(y_check.size()));
  const Eigen::MatrixXd G = A.transpose() * A;
  const Eigen::VectorXd Aty = A.transpose() * yv;
  // The equilibrium is kept: f(0) = 0 (alpha(0) = beta(0) = 0, SPEC 3-4).
  std::vector<Eigen::RowVectorXd> rows{basis.row(0.0)};
  std::vector<double> vals{0.0};
  Attempt at;
  for (at.rounds = 0; at.rounds < kMaxActiveRounds; ++at.rounds) {
    Eigen::MatrixXd E(static_cast<Eigen::Index>(rows.size()), basis.size());
    Eigen::VectorXd e(static_cast<Eigen::Index>(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) {
      E.row(static_cast<Eigen::Index>(i)) = rows[i];
      e[static_cast<Eigen::Index>(i)] = vals[i];
    }
    Eigen::VectorXd lambda;
    if (static_cast<Eigen::Index>(rows.size()) > basis.size() || !constrained_ls(G, Aty, E, e, at.c, &lambda))
      return at;
    // A safety row whose multiplier pulls f toward the unsafe side is not
    // binding: drop the worst such row (row 0, f(0) = 0, always stays). For
    // upper rows f >= y the multiplier must be <= 0, for lower rows >= 0.
    {
      Eigen::Index drop = -1;
      double worst = 1e-12 * (1.0 + lambda.cwiseAbs().maxCoeff());
      for (Eigen::Index i = 1; i < lambda.size(); ++i) {
        const double wrong = side == Side::Upper ? lambda[i] : -lambda[i];
        if (wrong > worst) {
          worst = wrong;
          drop = i;
        }
      }
      if (drop > 0) {
        rows.erase(rows.begin() + drop);
        vals.erase(vals.begin() + drop);
        continue;
      }
    }
    // The worst violation, samples first, then the check grid once the samples are clean.
    bool added = false;
    for (int pass = 0; pass < 2 && !added; ++pass) {
      const Eigen::MatrixXd& M = pass == 0 ? A : C;
      const Eigen::VectorXd& target = pass == 0 ? yv : yc;
      const Eigen::VectorXd f = M * at.c;
      Eigen::Index worst = -1;
      double worst_v = slack;
      for (Eigen::Index i = 0; i < f.size(); ++i) {
        const double v = violation(f[i], target[i], side);
        if (v > worst_v) {
          worst_v = v;
          worst = i;
        }
      }
      if (worst >= 0) {
        rows.push_back(M.row(worst));
        vals.push_back(target[worst]);
        added = true;
      }
    }
    if (!added) {
      at.ok = true;
      return at;
    }
  }
  return at;
}

}  // namespace

CurveFit fit_curve(const std::vector<double>& rho, const std::vector<double>& y,
                   const std::vector<double>& rho_check, const std::vector<double>& y_check, Side side,
                   const config::FitOptions& options) {
  CurveFit best;
  double scale = 1.0;
  for (double v : y) scale = std::max(scale, 1.0 + std::abs(v));
  const double slack = kSafetySlack * scale;
  const int max_k = std::max(options.min_order, std::min(options.max_order, static_cast<int>(rho.size() - 1) / 2));
  for (int K = options.min_order; K <= max_k; ++K) {
    Eigen::VectorXd c;
    int rounds = 0;
    const Basis basis{K, options.method == config::FitMethod::Conservative};
    if (options.method == config::FitMethod::LeastSquares) {
      const Eigen::MatrixXd A = basis.design(rho);
      c = A.colPivHouseholderQr().solve(
          Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())));
    } else {
      const Attempt at = conservative_fit(rho, y, rho_check, y_check, side, basis, slack);
      if (at.ok) {
        c = at.c;
        rounds = at.rounds;
      } else {
        // Over-constrained at this order: least squares through f(0) = 0, then
        // lifted to the safe side by t |sin(rho/2)|, which vanishes at 0 and
        // grows like |rho| / 2, as the violation of a fit through 0 does.
        const Eigen::MatrixXd A = basis.design(rho), C = basis.design(rho_check);
        const Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
        const Eigen::MatrixXd E = basis.row(0.0);
        if (!constrained_ls(A.transpose() * A, A.transpose() * yv, E, Eigen::VectorXd::Zero(1), c)) {
          best.message = "singular least-squares system at order " + std::to_string(K);
          continue;
        }
        double t = 0.0;
        const Eigen::VectorXd fa = A * c, fc = C * c;
        auto lift = [&](double r, double f, double target) {
          const double v = violation(f, target, side), w = std::abs(std::sin(0.5 * r));
          if (v > 0.0) t = std::max(t, w > 1e-12 ? v / w : std::numeric_limits<double>::infinity());
        };
        for (Eigen::Index i = 0; i < fa.size(); ++i) lift(rho[static_cast<size_t>(i)], fa[i], y[static_cast<size_t>(i)]);
        for (Eigen::Index i = 0; i < fc.size(); ++i)
          lift(rho_check[static_cast<size_t>(i)], fc[i], y_check[static_cast<size_t>(i)]);
        if (!std::isfinite(t)) {
          best.message = "a sample at rho = 0 is not 0: cannot keep the equilibrium";
          continue;
        }
        c[2 * K + 1] += (side == Side::Upper ? 1.0 : -1.0) * (t * (1.0 + 1e-12) + slack);
        rounds = -1;
      }
    }
    CurveFit fit;
    fit.ok = true;
    fit.series = basis.series(c);
    fit.widen_rounds = rounds;
    fit.safety_slack = slack;
    fit.check_points = static_cast<int>(rho_check.size());
    for (size_t i = 0; i < rho.size(); ++i) {
      const double f = fit.series.value(rho[i]);
      fit.max_error_samples = std::max(fit.max_error_samples, std::abs(f - y[i]));
      fit.max_violation_check = std::max(fit.max_violation_check, violation(f, y[i], side));
    }
    for (size_t i = 0; i < rho_check.size(); ++i) {
      const double f = fit.series.value(rho_check[i]);
      fit.max_error_check = std::max(fit.max_error_check, std::abs(f - y_check[i]));
      fit.max_violation_check = std::max(fit.max_violation_check, violation(f, y_check[i], side));
    }
    fit.within_tolerance = fit.max_error_check <= options.tolerance;
    // The first order within tolerance; failing that, the order with the
    // smallest check error (higher orders are not always better once the
    // active set is cut off).
    if (!best.ok || fit.within_tolerance || fit.max_error_check < best.max_error_check) best = fit;
    if (fit.within_tolerance) break;
  }
  if (!best.ok) best.message = "no order in [min_order, max_order] admits a safe fit";
  return best;
}

}  // namespace pullbounds::fit
