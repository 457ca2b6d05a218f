// Dubins words (pullbounds/dubins.h) end where they should and the shortest is shortest.
#include "geometry/random.h"
#include "pullbounds_internal/box_qp.h"
#include "pullbounds/dubins.h"
#include "pullbounds/planner.h"
#include "pullbounds/pull_ddp.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;

double angle_gap(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

TEST(Dubins, EveryWordEndsAtTheGoalPose) {
  geometry::Random rng(9);
  int words = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Pose2 s{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-4, 4)};
    const Pose2 g{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-4, 4)};
    const double r = rng.uniform(0.05, 0.6);
    const auto all = dubins_candidates(s, g, r);
    ASSERT_GE(all.size(), 4u);  // the four CSC words always exist
    for (const auto& p : all) {
      const Pose2 e = p.at(p.length());
      EXPECT_NEAR(e.x, g.x, 1e-9) << p.word_name();
      EXPECT_NEAR(e.y, g.y, 1e-9) << p.word_name();
      EXPECT_LT(angle_gap(e.heading, g.heading), 1e-9) << p.word_name();
      ++words;
    }
    const auto best = shortest_dubins(s, g, r);
    for (const auto& p : all) EXPECT_LE(best.length(), p.length() + 1e-15);
    // No path of bounded curvature is shorter than the straight distance.
    EXPECT_GE(best.length(), std::hypot(g.x - s.x, g.y - s.y) - 1e-12);
  }
  EXPECT_GT(words, 2000);
}

TEST(Dubins, AlignedPosesGiveTheStraightLine) {
  const auto p = shortest_dubins({0, 0, 0.3}, {std::cos(0.3), std::sin(0.3), 0.3}, 0.2);
  EXPECT_NEAR(p.length(), 1.0, 1e-12);
}

}  // namespace
