#include "fit/dual_qp.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <vector>

namespace pullbounds::fit {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

DualQpResult solve_dual_qp(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::MatrixXd& E,
                           const Eigen::VectorXd& e, const Eigen::MatrixXd& C, const Eigen::VectorXd& c,
                           const DualQpOptions& options) {
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  DualQpResult res;
  const Eigen::Index n = G.rows();
  const Eigen::Index ne = E.cols(), ni = C.cols();
  Eigen::LLT<Mat> llt(G);
  if (llt.info() != Eigen::Success) {
    res.status = DualQpResult::Status::NotConvex;
    res.message = "G is not positive definite";
    return res;
  }
  const Mat Ginv = llt.solve(Mat::Identity(n, n));
  Vec x = -llt.solve(g);

  // Active set: the equalities (always, first), then inequality indices.
  std::vector<Eigen::Index> active;  // inequality indices
  Vec u(0);                          // multipliers: ne equalities, then one per active inequality
  auto normals = [&](Mat& N) {
    N.resize(n, ne + static_cast<Eigen::Index>(active.size()));
    if (ne) N.leftCols(ne) = E;
    for (size_t k = 0; k < active.size(); ++k) N.col(ne + static_cast<Eigen::Index>(k)) = C.col(active[k]);
  };
  // The projection onto the equalities: x = x0 - Ginv E (E^T Ginv E)^-1 (E^T x0 - e).
  if (ne > 0) {
    const Mat GE = Ginv * E;
    const Eigen::FullPivLU<Mat> lu(E.transpose() * GE);
    if (!lu.isInvertible()) {
      res.status = DualQpResult::Status::Infeasible;
      res.message = "dependent equality constraints";
      return res;
    }
    const Vec lambda = lu.solve(E.transpose() * x - e);
    x -= GE * lambda;
    u = lambda;  // free sign, never dropped
  }

  Mat N;
  for (;;) {
    // The most violated inequality.
    Eigen::Index p = -1;
    double worst = -options.feasibility_tolerance;
    for (Eigen::Index i = 0; i < ni; ++i) {
      const double s = C.col(i).dot(x) - c[i];
      if (s < worst) {
        worst = s;
        p = i;
      }
    }
    if (p < 0) break;  // optimal
    const Vec np = C.col(p);
    double up = 0.0;
    for (;;) {
      if (++res.iterations > options.max_iterations) {
        res.status = DualQpResult::Status::IterationLimit;
        res.message = "dual QP iteration limit";
        res.x = x;
        return res;
      }
      normals(N);
      Vec z, r;
      if (N.cols() == 0) {
        z = Ginv * np;
        r.resize(0);
      } else {
        const Mat GN = Ginv * N;
        Eigen::LDLT<Mat> m(N.transpose() * GN);
        const Vec Gnp = Ginv * np;
        r = m.solve(N.transpose() * Gnp);  // N* n_p
        z = Gnp - GN * r;                  // H n_p
      }
      // Dual step limit: an active inequality whose multiplier reaches 0.
      double t1 = kInf;
      Eigen::Index drop = -1;
      for (Eigen::Index k = ne; k < r.size(); ++k) {
        if (r[k] > 0) {
          const double ratio = u[k] / r[k];
          if (ratio < t1) {
            t1 = ratio;
            drop = k;
          }
        }
      }
      const double zn = z.dot(np);
      const double s = np.dot(x) - c[p];
      const double t2 = zn > options.dependence_tolerance * np.squaredNorm() ? -s / zn : kInf;
      const double t = std::min(t1, t2);
      if (!std::isfinite(t)) {
        res.status = DualQpResult::Status::Infeasible;
        res.message = "the constraints are infeasible (inequality " + std::to_string(p) + " cannot join " +
                      std::to_string(active.size()) + " active ones)";
        res.x = x;
        return res;
      }
      if (std::isfinite(t2)) x += t * z;
      if (r.size() > 0) u -= t * r;
      up += t;
      if (t == t2) {
        // Full step: p joins the active set.
        active.push_back(p);
        u.conservativeResize(u.size() + 1);
        u[u.size() - 1] = up;
        break;
      }
      // Partial step: drop the constraint whose multiplier hit 0, then retry p.
      const Eigen::Index k = drop - ne;
      active.erase(active.begin() + k);
      Vec v(u.size() - 1);
      v << u.head(drop), u.tail(u.size() - drop - 1);
      u = v;
    }
  }
  res.x = x;
  res.active = static_cast<int>(active.size());
  return res;
}

}  // namespace pullbounds::fit
