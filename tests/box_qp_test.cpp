// The box-constrained QP of the DDP (pullbounds_internal/box_qp.h) meets its KKT conditions.
#include "geometry/random.h"
#include "pullbounds_internal/box_qp.h"
#include "pullbounds/dubins.h"
#include "pullbounds/planner.h"
#include "pullbounds/pull_ddp.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;

TEST(BoxQp, SolutionsMeetTheKktConditions) {
  geometry::Random rng(4);
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Matrix2d M;
    M << rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1);
    const Eigen::Matrix2d H = M * M.transpose() + 1e-3 * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d g(rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Eigen::Vector2d lo(rng.uniform(-1, 0), trial % 2 ? -INFINITY : rng.uniform(-1, 0));
    const Eigen::Vector2d hi(rng.uniform(0, 1), trial % 3 ? INFINITY : rng.uniform(0, 1));
    const auto r = solve_box_qp<2>(H, g, lo, hi, Eigen::Vector2d::Zero());
    ASSERT_EQ(r.status, BoxQpStatus::Converged);
    const Eigen::Vector2d grad = H * r.x + g;
    for (int i = 0; i < 2; ++i) {
      EXPECT_GE(r.x[i], lo[i] - 1e-15);
      EXPECT_LE(r.x[i], hi[i] + 1e-15);
      const double tol = 1e-9 * (1 + g.norm());
      if (r.x[i] > lo[i] + 1e-12 && r.x[i] < hi[i] - 1e-12) EXPECT_NEAR(grad[i], 0.0, tol) << trial;
      else if (r.x[i] <= lo[i] + 1e-12) EXPECT_GE(grad[i], -tol) << trial;
      else EXPECT_LE(grad[i], tol) << trial;
    }
  }
}

}  // namespace
