// The pull's cost and its DDP (pullbounds/pull_ddp.h): derivatives against finite differences,
// a first-order stationary point of the true objective.
#include "geometry/random.h"
#include "pullbounds_internal/box_qp.h"
#include "pullbounds/dubins.h"
#include "pullbounds/planner.h"
#include "pullbounds/pull_ddp.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;

// Synthetic bounds omega = -k sin(rho) (upper k = 6, lower k = 12).
std::pair<TabulatedCurve, TabulatedCurve> sine_bounds() {
  FourierSeries up, lo;
  up.a = {0, 0};
  up.b = {0, -6};
  lo.a = {0, 0};
  lo.b = {0, -12};
  return {TabulatedCurve(up, TabulatedCurve::Side::Upper), TabulatedCurve(lo, TabulatedCurve::Side::Lower)};
}

double total_cost(const TabulatedCurve& u, const TabulatedCurve& l, const PullState& x0, const Eigen::Vector4d& target,
                  const std::vector<PullControl>& U) {
  PullState X = x0;
  for (const auto& c : U) X = pull_step(u, l, X, c);
  return pull_final_cost(X, target, PullCost{});
}

TEST(PullCost, GradientMatchesFiniteDifferencesAndTheMajoriserLiesAbove) {
  geometry::Random rng(12);
  const PullCost c;
  const Eigen::Vector4d target(0.3, 0.2, 1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    PullState X;
    X << rng.uniform(0, 0.6), rng.uniform(0, 0.4), rng.uniform(0, 2), rng.uniform(0, 2), rng.uniform(0, 1);
    PullState g, hx, hm;
    pull_final_cost(X, target, c, &g, &hx);
    pull_final_cost(X, target, c, nullptr, &hm, true);
    for (int j = 0; j < 5; ++j) {
      const double h = 1e-6;
      PullState p = X, m = X;
      p[j] += h;
      m[j] -= h;
      EXPECT_NEAR(g[j], (pull_final_cost(p, target, c) - pull_final_cost(m, target, c)) / (2 * h), 1e-4 * (1 + std::abs(g[j])));
      PullState gp, gm;
      pull_final_cost(p, target, c, &gp);
      pull_final_cost(m, target, c, &gm);
      EXPECT_NEAR(hx[j], (gp[j] - gm[j]) / (2 * h), 1e-3 * (1 + std::abs(hx[j])));
      EXPECT_GE(hm[j], hx[j] - 1e-12);
      // The majorising quadratic at X lies above the cost along coordinate j.
      const double step = rng.uniform(-0.5, 0.5);
      PullState Y = X;
      Y[j] += step;
      const double q = pull_final_cost(X, target, c) + g[j] * step + 0.5 * hm[j] * step * step;
      EXPECT_GE(q, pull_final_cost(Y, target, c) - 1e-9);
    }
  }
}

TEST(PullDdp, ReachesAStationaryPointOfTheTrueObjective) {
  const auto [up, lo] = sine_bounds();
  PullState x0;
  x0 << 0, 0, 1.0, 0.6, 0;  // bounds apart; the pull must bring them together
  const Eigen::Vector4d target(0.15, 0.05, 0.2, 0.2);
  std::vector<PullControl> U(20, PullControl(0.005, 0.2 - M_PI + M_PI));  // heading 0.2
  for (auto& u : U) u[1] = 0.3;
  DdpOptions o;
  o.max_iterations = 500;
  o.tolerance_cost = 1e-12;
  const DdpResult r = solve_pull_ddp(up, lo, x0, target, U, PullCost{}, o);
  EXPECT_LT(r.cost, r.initial_cost);
  ASSERT_EQ(r.U.size(), 20u);
  ASSERT_EQ(r.X.size(), 21u);
  // The returned states are the rollout of the returned controls.
  EXPECT_NEAR(total_cost(up, lo, x0, target, r.U), r.cost, 1e-12 * (1 + r.cost));
  // First-order optimality by central differences: zero gradient on free
  // controls, the right sign on controls at a bound of d.
  const double scale = 1 + r.cost;
  for (size_t i = 0; i < r.U.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      auto p = r.U, m = r.U;
      const double h = 1e-7;
      p[i][j] += h;
      m[i][j] -= h;
      const double g = (total_cost(up, lo, x0, target, p) - total_cost(up, lo, x0, target, m)) / (2 * h);
      EXPECT_GE(r.U[i][0], 0.0);
      EXPECT_LE(r.U[i][0], o.d_max);
      if (j == 0 && r.U[i][0] >= o.d_max - 1e-12) EXPECT_LE(g, 1e-3 * scale) << i;
      else if (j == 0 && r.U[i][0] <= 1e-12) EXPECT_GE(g, -1e-3 * scale) << i;
      else EXPECT_NEAR(g, 0.0, 1e-2 * scale) << i << " " << j << " status " << to_string(r.status);
    }
}

}  // namespace
