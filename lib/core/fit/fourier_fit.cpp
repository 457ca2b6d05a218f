#include "fit/fourier_fit.h"

#include "fit/dual_qp.h"
#include "pullbounds/angles.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace pullbounds::fit {
namespace {

// Ridge added to G = A^T A, relative to its largest diagonal entry.
constexpr double kRidge = 1e-10;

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
};

// The weighted least-squares fit on the objective rows (rho, y, weight),
// through f(0) = 0, on the safe side of every constraint point (rho_c, y_c):
// a strictly convex QP (a small ridge keeps G definite when there are fewer
// rows than coefficients), solved by the dual active-set method (dual_qp.h).
Attempt conservative_fit(const std::vector<double>& rho, const std::vector<double>& y,
                         const std::vector<double>& weight, const std::vector<double>& rho_c,
                         const std::vector<double>& y_c, Side side, const Basis& basis, double slack) {
  // f(0) = 0 is eliminated, not imposed: with e = row(0) (e_0 = 1),
  // c_0 = -sum_{j>=1} e_j c_j, so every row r becomes r_red = r[1:] - r_0 e[1:]
  // and the equilibrium holds exactly whatever the QP's round-off.
  const Eigen::RowVectorXd e = basis.row(0.0);
  const Eigen::Index n = basis.size() - 1;
  auto reduce = [&](const Eigen::MatrixXd& M) {
    return Eigen::MatrixXd(M.rightCols(n) - M.col(0) * e.tail(n));
  };
  Eigen::MatrixXd A = reduce(basis.design(rho));
  Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    A.row(i) *= weight[static_cast<size_t>(i)];
    yv[i] *= weight[static_cast<size_t>(i)];
  }
  Eigen::MatrixXd G = A.transpose() * A;
  const double ridge = kRidge * (1.0 + G.diagonal().maxCoeff());
  G.diagonal().array() += ridge;
  const Eigen::VectorXd g = -(A.transpose() * yv);
  // Upper: f(rho_c) >= y_c; lower: -f(rho_c) >= -y_c. The fit is asked for
  // half the slack inside, so the final check has room for round-off.
  const double sign = side == Side::Upper ? 1.0 : -1.0;
  const Eigen::MatrixXd R = reduce(basis.design(rho_c));
  const Eigen::MatrixXd C = sign * R.transpose();
  const Eigen::VectorXd c =
      sign * Eigen::Map<const Eigen::VectorXd>(y_c.data(), static_cast<Eigen::Index>(y_c.size()));
  DualQpOptions o;
  o.feasibility_tolerance = 0.5 * slack;
  const DualQpResult r = solve_dual_qp(G, g, Eigen::MatrixXd(n, 0), Eigen::VectorXd(0), C, c, o);
  Attempt at;
  at.ok = r.ok();
  if (at.ok) {
    at.c.resize(basis.size());
    at.c.tail(n) = r.x;
    at.c[0] = -e.tail(n).dot(r.x);
  }
  return at;
}

}  // namespace

namespace {

constexpr int kDominationRounds = 8;
// A cell node this close to rho = 0 is the equilibrium itself.
constexpr double kZeroNode = 1e-12;
constexpr int kLiftDoublings = 60;
constexpr double kDominationMarginFactor = 2.0;  // extra constraint margin: this many times M2 w^2 / 8

// Node targets: at each node the stricter of the adjacent certified cells.
void node_targets(const CellSet& cells, Side side, std::vector<double>& r, std::vector<double>& t) {
  const auto& rho = cells.rho;
  const auto& cert = cells.side(side);
  for (size_t j = 0; j < rho.size(); ++j) {
    bool any = false;
    double v = side == Side::Upper ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    for (size_t c : {j - 1, j}) {
      if (c >= cells.size() || !cells.certified(c)) continue;  // j - 1 wraps to huge at j = 0
      const double x = cert[2 * c] + cert[2 * c + 1] * std::sin(rho[j]);
      v = side == Side::Upper ? std::max(v, x) : std::min(v, x);
      any = true;
    }
    // rho = 0 is the equality f(0) = 0 already (its certificate is 0 there):
    // a duplicate row would only turn round-off into "infeasible".
    if (!any || std::abs(rho[j]) <= kZeroNode) continue;
    r.push_back(rho[j]);
    t.push_back(v);
  }
}

// The certificate of the cell holding rho.
double cert_at(const CellSet& cells, Side side, double rho) {
  const auto& g = cells.rho;
  const size_t c = static_cast<size_t>(std::upper_bound(g.begin(), g.end(), rho) - g.begin());
  const size_t k = std::min(c == 0 ? 0 : c - 1, g.size() - 2);
  return cells.line_at(side, k, std::sin(rho));
}

// The objective rows of the conservative fit: the samples at weight 1 and
// the node certificates (node_r, node_t: the tightest the fit may come; none
// without cells) for |rho| <= kWeightedRange; rows there get the relative weight
//   w = W Y / (|t| + kWeightFloor Y) (max(|rho|, kWeightRhoFloor) / kWeightedRange)^(-1/2)
// (W = equilibrium_weight, Y = max |y|, t the row's target), so the fit is
// judged near the equilibrium by its relative error, as the distance to
// convergence and the planner's final widths judge it: a distance pulled is
// int drho / |gamma|, whose change is int (delta gamma / gamma^2) drho, and
// the rows are uniform in rho while that integral is uniform in log rho
// (hence the rho^-1/2 on a squared objective). Sample rows keep at least 1.
constexpr double kWeightedRange = 0.5 * kPi;  // rad
constexpr double kWeightFloor = 0.01;
constexpr double kWeightRhoFloor = 0.01;  // rad

void objective_rows(const std::vector<double>& rho, const std::vector<double>& y, const std::vector<double>& node_r,
                    const std::vector<double>& node_t, double W, std::vector<double>& orho, std::vector<double>& oy,
                    std::vector<double>& ow) {
  orho = rho;
  oy = y;
  ow.assign(rho.size(), 1.0);
  if (!(W > 0.0)) return;
  for (size_t j = 0; j < node_r.size(); ++j)
    if (std::abs(node_r[j]) <= kWeightedRange) {
      orho.push_back(node_r[j]);
      oy.push_back(node_t[j]);
      ow.push_back(0.0);
    }
  double Y = 0.0;
  for (double v : y) Y = std::max(Y, std::abs(v));
  if (!(Y > 0.0)) return;
  for (size_t i = 0; i < orho.size(); ++i) {
    const double r = std::abs(orho[i]);
    if (r > kWeightedRange) continue;
    const double w = W * Y / (std::abs(oy[i]) + kWeightFloor * Y) / std::sqrt(std::max(r, kWeightRhoFloor) / kWeightedRange);
    ow[i] = std::max(ow[i], w);
  }
}

}  // namespace

const char* to_string(FitStatus status) {
  switch (status) {
    case FitStatus::Fitted: return "fitted";
    case FitStatus::Unproven: return "unproven";
    case FitStatus::Failed: return "failed";
  }
  return "?";
}

CurveFit fit_curve(const std::vector<double>& rho, const std::vector<double>& y,
                   const std::vector<double>& rho_check, const std::vector<double>& y_check, Side side,
                   const FitOptions& options, const CellSet* cells) {
  if (const auto broken = options.validate(); !broken.empty()) {
    std::string all;
    for (const auto& b : broken) all += (all.empty() ? "" : "; ") + b;
    throw std::invalid_argument(all);
  }
  double scale = 1.0;
  for (double v : y) scale = std::max(scale, 1.0 + std::abs(v));
  const double slack = kSafetySlack * scale;
  const bool conservative = options.method == FitMethod::Conservative;
  const bool use_cells = conservative && cells != nullptr;
  const int max_k = std::max(options.min_order, std::min(options.max_order, static_cast<int>(rho.size() - 1) / 2));
  const double lift_sign = side == Side::Upper ? 1.0 : -1.0;
  DominationOptions dom;
  dom.slack = slack;

  // Constraint targets and objective rows do not depend on the order K.
  std::vector<double> node_r, node_t, orho, oy, ow;
  if (use_cells) node_targets(*cells, side, node_r, node_t);
  if (conservative) objective_rows(rho, y, node_r, node_t, options.equilibrium_weight, orho, oy, ow);

  auto fit_order = [&](int K) {
    CurveFit fit;
    const Basis basis{K, conservative};
    Eigen::VectorXd c;
    // The proof of the series c as it stands (set when the rounds end on a
    // proven fit, dropped when c is lifted): the same series is proven once.
    std::optional<DominationReport> proof;
    if (!conservative) {
      const Eigen::MatrixXd A = basis.design(rho);
      c = A.colPivHouseholderQr().solve(
          Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())));
    } else {
      std::vector<double> cr = use_cells ? node_r : rho_check, cy = use_cells ? node_t : y_check;
      bool have = false;
      for (int round = 0; round < (use_cells ? kDominationRounds : 1); ++round) {
        const Attempt at = conservative_fit(orho, oy, ow, cr, cy, side, basis, slack);
        if (!at.ok) break;
        c = at.c;
        have = true;
        if (!use_cells) break;
        const DominationReport rep = check_domination(basis.series(c), side, *cells, dom);
        if (rep.ok) {
          proof = rep;
          break;
        }
        have = round + 1 < kDominationRounds;  // the last round's failures go to the lift below
        const double M2 = series_curvature_bound(basis.series(c));
        for (const DominationFailure& f : rep.failures) {
          const double m = 0.5 * (f.rho_lo + f.rho_hi), w = f.rho_hi - f.rho_lo;
          cr.push_back(m);
          cy.push_back(cert_at(*cells, side, m) + lift_sign * (kDominationMarginFactor * M2 * w * w / 8.0 + f.deficit));
        }
      }
      if (!have) {
        // Least squares through f(0) = 0, the lift below makes it safe.
        const Eigen::MatrixXd A = basis.design(rho);
        const Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
        if (!constrained_ls(A.transpose() * A, A.transpose() * yv, basis.row(0.0), Eigen::VectorXd::Zero(1), c)) {
          fit.message = "singular least-squares system at order " + std::to_string(K);
          return fit;
        }
      }
      // Safety net: lift by t |sin(rho/2)| until the samples, the check grid
      // and (with cells) the proof are all satisfied.
      auto safe_now = [&](const Eigen::VectorXd& cc, bool prove) {
        const FourierSeries sr = basis.series(cc);
        for (size_t i = 0; i < rho.size(); ++i)
          if (violation(sr.value(rho[i]), y[i], side) > slack) return false;
        for (size_t i = 0; i < rho_check.size(); ++i)
          if (violation(sr.value(rho_check[i]), y_check[i], side) > slack) return false;
        return !use_cells || !prove || check_domination(sr, side, *cells, dom).ok;
      };
      if (!safe_now(c, !proof.has_value())) {
        proof.reset();
        double t = 1e-6 * scale;
        Eigen::VectorXd lifted = c;
        bool done = false;
        for (int k = 0; k < kLiftDoublings && !done; ++k, t *= 2.0) {
          lifted = c;
          lifted[2 * K + 1] += lift_sign * t;
          done = safe_now(lifted, true);
        }
        if (!done) {
          fit.message = "no safe fit at order " + std::to_string(K);
          return fit;
        }
        c = lifted;
      }
    }
    fit.status = FitStatus::Fitted;
    fit.series = basis.series(c);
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
    if (use_cells) {
      const DominationReport rep = proof ? *proof : check_domination(fit.series, side, *cells, dom);
      fit.cells_given = true;
      fit.dominates_cells = rep.ok;
      fit.min_cell_margin = rep.min_margin;
    }
    if (conservative && !fit.safe()) fit.status = FitStatus::Unproven;
    return fit;
  };

  // The highest order that admits a fit (few samples can make the top ones singular).
  CurveFit best;
  int top = max_k;
  for (; top >= options.min_order && conservative; --top) {
    best = fit_order(top);
    if (best.status != FitStatus::Failed) break;
  }
  if (best.status != FitStatus::Failed && best.within_tolerance && conservative) {
    // The smallest order within tolerance, by bisection on [min_order, top).
    int lo = options.min_order, hi = top;
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      CurveFit f = fit_order(mid);
      if (f.usable() && f.within_tolerance) {
        best = f;
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
  } else if (!conservative) {
    for (int K = options.min_order; K <= max_k; ++K) {
      CurveFit f = fit_order(K);
      if (f.status == FitStatus::Failed) continue;
      if (best.status == FitStatus::Failed || f.within_tolerance || f.max_error_check < best.max_error_check) best = f;
      if (f.within_tolerance) break;
    }
  }
  if (best.status == FitStatus::Failed && best.message.empty()) best.message = "no order in [min_order, max_order] admits a safe fit";
  return best;
}

}  // namespace pullbounds::fit
