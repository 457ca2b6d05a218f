// The dual active-set QP (fit/dual_qp.h) against an independent brute force:
// the optimum of a strictly convex QP is the equality-constrained minimum of
// its active set, so the best feasible point over every subset of at most n
// constraints, each solved as equalities, is the optimum.
#include "fit/dual_qp.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

namespace pf = pullbounds::fit;

namespace {
double objective(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(G * x) + g.dot(x);
}

// Brute force over subsets S of the inequalities (|S| + equalities <= n).
bool brute_force(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::MatrixXd& E,
                 const Eigen::VectorXd& e, const Eigen::MatrixXd& C, const Eigen::VectorXd& c, double& best) {
  const int n = static_cast<int>(G.rows()), m = static_cast<int>(C.cols()), ne = static_cast<int>(E.cols());
  best = 1e300;
  bool found = false;
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    const int k = __builtin_popcount(mask);
    if (k + ne > n) continue;
    Eigen::MatrixXd N(n, k + ne);
    Eigen::VectorXd b(k + ne);
    N.leftCols(ne) = E;
    b.head(ne) = e;
    int col = ne;
    for (int i = 0; i < m; ++i)
      if (mask & (1u << i)) {
        N.col(col) = C.col(i);
        b[col++] = c[i];
      }
    // KKT: [G -N; N^T 0] [x; l] = [-g; b]
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k + ne, n + k + ne);
    K.topLeftCorner(n, n) = G;
    K.topRightCorner(n, k + ne) = -N;
    K.bottomLeftCorner(k + ne, n) = N.transpose();
    Eigen::VectorXd rhs(n + k + ne);
    rhs << -g, b;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd x = lu.solve(rhs).head(n);
    if (((C.transpose() * x - c).array() < -1e-9).any()) continue;
    if (ne && ((E.transpose() * x - e).cwiseAbs().array() > 1e-9).any()) continue;
    best = std::min(best, objective(G, g, x));
    found = true;
  }
  return found;
}
}  // namespace

TEST(DualQp, MatchesBruteForceOverRandomProblems) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> nd;
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 2 + trial % 4, m = 3 + trial % 9, ne = trial % 3 == 0 ? 1 : 0;
    Eigen::MatrixXd R(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) R(i, j) = nd(rng);
    const Eigen::MatrixXd G = R * R.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd g(n), c(m), e(ne);
    Eigen::MatrixXd C(n, m), E(n, ne);
    for (int i = 0; i < n; ++i) g[i] = nd(rng);
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < n; ++i) C(i, j) = nd(rng);
      c[j] = nd(rng);
    }
    if (trial % 7 == 0 && m >= 2) C.col(1) = 2.0 * C.col(0);  // parallel normals, as neighbouring fit points give
    for (int k = 0; k < ne; ++k) {
      for (int i = 0; i < n; ++i) E(i, k) = nd(rng);
      e[k] = nd(rng);
    }
    double best;
    const bool exists = brute_force(G, g, E, e, C, c, best);
    const pf::DualQpResult r = pf::solve_dual_qp(G, g, E, e, C, c);
    if (!exists) {
      // Brute force finds no KKT point: the QP is infeasible (or only degenerate vertices exist).
      if (!r.ok()) ++infeasible;
      continue;
    }
    ASSERT_TRUE(r.ok()) << "trial " << trial << ": " << r.message;
    ++feasible;
    EXPECT_TRUE(((C.transpose() * r.x - c).array() >= -1e-9).all()) << "trial " << trial;
    if (ne) {
      EXPECT_LT((E.transpose() * r.x - e).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    }
    EXPECT_NEAR(objective(G, g, r.x), best, 1e-8 * (1.0 + std::abs(best))) << "trial " << trial;
  }
  EXPECT_GT(feasible, 200);
  EXPECT_GT(infeasible, 0);
}

TEST(DualQp, RefusesAnIndefiniteHessian) {
  const Eigen::MatrixXd G = -Eigen::MatrixXd::Identity(2, 2);
  const auto r = pf::solve_dual_qp(G, Eigen::VectorXd::Zero(2), Eigen::MatrixXd(2, 0), Eigen::VectorXd(0),
                                   Eigen::MatrixXd(2, 0), Eigen::VectorXd(0));
  EXPECT_EQ(r.status, pf::DualQpResult::Status::NotConvex);
}

TEST(DualQp, ReportsContradictoryConstraints) {
  // x >= 1 and -x >= 0 (x <= 0).
  Eigen::MatrixXd C(1, 2);
  C << 1.0, -1.0;
  Eigen::VectorXd c(2);
  c << 1.0, 0.0;
  const auto r = pf::solve_dual_qp(Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Zero(1), Eigen::MatrixXd(1, 0),
                                   Eigen::VectorXd(0), C, c);
  EXPECT_EQ(r.status, pf::DualQpResult::Status::Infeasible);
}
