#include "fit/fourier_fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace pullbounds::fit {
namespace {

constexpr int kMaxActiveRounds = 200;

// Row of the design matrix at rho: [1, cos rho, sin rho, ..., cos K rho, sin K rho].
Eigen::RowVectorXd basis_row(double rho, int K) {
  Eigen::RowVectorXd r(2 * K + 1);
  r[0] = 1.0;
  for (int k = 1; k <= K; ++k) {
    r[2 * k - 1] = std::cos(k * rho);
    r[2 * k] = std::sin(k * rho);
  }
  return r;
}

Eigen::MatrixXd design(const std::vector<double>& rho, int K) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rho.size()), 2 * K + 1);
  for (size_t i = 0; i < rho.size(); ++i) A.row(static_cast<Eigen::Index>(i)) = basis_row(rho[i], K);
  return A;
}

FourierSeries to_series(const Eigen::VectorXd& c, int K) {
  FourierSeries s;
  s.a.assign(static_cast<size_t>(K + 1), 0.0);
  s.b.assign(static_cast<size_t>(K + 1), 0.0);
  s.a[0] = c[0];
  for (int k = 1; k <= K; ++k) {
    s.a[k] = c[2 * k - 1];
    s.b[k] = c[2 * k];
  }
  return s;
}

// min |A c - y|^2 subject to E c = e, by the KKT system; false if singular.
bool constrained_ls(const Eigen::MatrixXd& G, const Eigen::VectorXd& Aty, const Eigen::MatrixXd& E,
                    const Eigen::VectorXd& e, Eigen::VectorXd& c) {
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
  c = lu.solve(rhs).head(n);
  return c.allFinite();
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
                         int K, double slack) {
  const Eigen::MatrixXd A = design(rho, K), C = design(rho_check, K);
  const Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  const Eigen::VectorXd yc =
      Eigen::Map<const Eigen::VectorXd>(y_check.data(), static_cast<Eigen::Index>(y_check.size()));
  const Eigen::MatrixXd G = A.transpose() * A;
  const Eigen::VectorXd Aty = A.transpose() * yv;
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> vals;
  Attempt at;
  for (at.rounds = 0; at.rounds < kMaxActiveRounds; ++at.rounds) {
    Eigen::MatrixXd E(static_cast<Eigen::Index>(rows.size()), 2 * K + 1);
    Eigen::VectorXd e(static_cast<Eigen::Index>(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) {
      E.row(static_cast<Eigen::Index>(i)) = rows[i];
      e[static_cast<Eigen::Index>(i)] = vals[i];
    }
    if (static_cast<int>(rows.size()) > 2 * K + 1 || !constrained_ls(G, Aty, E, e, at.c)) return at;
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
    if (options.method == config::FitMethod::LeastSquares) {
      const Eigen::MatrixXd A = design(rho, K);
      c = A.colPivHouseholderQr().solve(
          Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())));
    } else {
      const Attempt at = conservative_fit(rho, y, rho_check, y_check, side, K, slack);
      if (at.ok) {
        c = at.c;
        rounds = at.rounds;
      } else {
        // Over-constrained at this order: least squares shifted to the safe side.
        const Eigen::MatrixXd A = design(rho, K), C = design(rho_check, K);
        c = A.colPivHouseholderQr().solve(
            Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())));
        double shift = 0.0;
        const Eigen::VectorXd fa = A * c, fc = C * c;
        for (Eigen::Index i = 0; i < fa.size(); ++i) shift = std::max(shift, violation(fa[i], y[i], side));
        for (Eigen::Index i = 0; i < fc.size(); ++i) shift = std::max(shift, violation(fc[i], y_check[i], side));
        c[0] += (side == Side::Upper ? 1.0 : -1.0) * (shift + slack);
        rounds = -1;
      }
    }
    CurveFit fit;
    fit.ok = true;
    fit.series = to_series(c, K);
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
    best = fit;
    if (fit.within_tolerance) break;
  }
  if (!best.ok) best.message = "no order in [min_order, max_order] admits a safe fit";
  return best;
}

}  // namespace pullbounds::fit
