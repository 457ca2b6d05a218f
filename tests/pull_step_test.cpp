// The planner's first-order pull step (pullbounds/pull_step.h) against finite differences.
#include "support/cell_sets.h"
#include "pullbounds/cell_envelope.h"
#include "pullbounds/linear_bound.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"
#include "pullbounds/pull_step.h"

#include "support/curve_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

namespace {

using namespace pullbounds::testing::curve_fixtures;

TEST(PullStep, JacobiansMatchCentralDifferences) {
  FourierSeries up, lo;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k <= 6; ++k) {
    up.a.push_back(n(rng) / (1 + k));
    up.b.push_back(k ? n(rng) / (1 + k) : 0.0);
    lo.a.push_back(n(rng) / (1 + k));
    lo.b.push_back(k ? n(rng) / (1 + k) : 0.0);
  }
  up.kink_zero = 3.0;
  lo.kink_pi = -2.0;
  const BoundCurves c = curves(up, lo);
  for (int trial = 0; trial < 200; ++trial) {
    pullbounds::PullState X;
    X << n(rng), n(rng), 3 * n(rng), 3 * n(rng), std::abs(n(rng));
    pullbounds::PullControl U(0.01 * std::abs(n(rng)), 3 * n(rng));
    pullbounds::PullStepJacobians J;
    pullbounds::pull_step(c, X, U, &J);
    const double h = 1e-6;
    for (int j = 0; j < 5; ++j) {
      pullbounds::PullState dp = X, dm = X;
      dp[j] += h;
      dm[j] -= h;
      const pullbounds::PullState fd = (pullbounds::pull_step(c, dp, U) - pullbounds::pull_step(c, dm, U)) / (2 * h);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(J.A(i, j), fd[i], 1e-6) << trial << " A" << i << j;
    }
    for (int j = 0; j < 2; ++j) {
      pullbounds::PullControl dp = U, dm = U;
      dp[j] += h;
      dm[j] -= h;
      const pullbounds::PullState fd = (pullbounds::pull_step(c, X, dp) - pullbounds::pull_step(c, X, dm)) / (2 * h);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(J.B(i, j), fd[i], 1e-6) << trial << " B" << i << j;
    }
  }
}

}  // namespace
