#include "geometry/random.h"
#include "mechanics/moment.h"
#include "mechanics/support_set.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pm = pullbounds::mechanics;

// The friction force on a point moving with velocity v is -v/|v| (mu = 1,
// unit pressure); its moment about the origin is x cross F. Computed here from
// the twist directly, independently of the closed form in moment.h.
static double moment_from_twist(double x1, double x2, double omega) {
  const double vx = -omega * x2, vy = 1.0 + omega * x1;
  const double s = std::hypot(vx, vy);
  return x1 * (-vy / s) - x2 * (-vx / s);
}

TEST(Moment, MatchesCrossProductOfFriction) {
  pullbounds::geometry::Random rng(1);
  for (int i = 0; i < 2000; ++i) {
    const double x1 = rng.uniform(-0.1, 0.1), x2 = rng.uniform(-0.1, 0.1), w = rng.uniform(-80, 80);
    EXPECT_NEAR(pm::moment(x1, x2, w).g, moment_from_twist(x1, x2, w), 1e-14);
  }
}

TEST(Moment, DerivativeMatchesCentralDifferences) {
  pullbounds::geometry::Random rng(2);
  for (int i = 0; i < 2000; ++i) {
    const double x1 = rng.uniform(-0.1, 0.1), x2 = rng.uniform(-0.1, 0.1), w = rng.uniform(-50, 50);
    if (std::hypot(-w * x2, 1 + w * x1) < 0.05) continue;  // near the COR the kink dominates
    const double h = 1e-6;
    const double fd = (pm::moment(x1, x2, w + h).g - pm::moment(x1, x2, w - h).g) / (2 * h);
    EXPECT_NEAR(pm::moment(x1, x2, w).dg, fd, 1e-6 * (1 + std::abs(fd)));
    EXPECT_LE(pm::moment(x1, x2, w).dg, 0.0);  // non-increasing (docs/theory.md §4)
  }
}

TEST(Moment, ZeroTwistGivesMinusX1AndCorIsNeutral) {
  EXPECT_DOUBLE_EQ(pm::moment(0.03, -0.02, 0.0).g, -0.03);
  // Exactly at the COR (x_r, 0) with x_r = -1/omega.
  // The moment there is set-valued in [-|x_r|, |x_r|]: any returned value must lie in it.
  for (double w : {20.0, -7.0, 3.0}) {
    const auto at = pm::moment(-1.0 / w, 0.0, w);
    EXPECT_TRUE(std::isfinite(at.g));
    EXPECT_LE(std::abs(at.g), 1.0 / std::abs(w));
  }
}

TEST(ContactFrame, PutsCopAtTheSpecifiedAngle) {
  pullbounds::geometry::Random rng(3);
  for (int i = 0; i < 500; ++i) {
    const pm::Vec2 contact(rng.uniform(-1, 1), rng.uniform(-1, 1)), cop(rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double rho = rng.uniform(-M_PI, M_PI);
    const pm::ContactFrame f = pm::contact_frame(contact, cop, rho);
    const double d = (cop - contact).norm();
    EXPECT_NEAR((f.to_frame(cop) - d * pm::Vec2(std::sin(rho), -std::cos(rho))).norm(), 0, 1e-12);
    EXPECT_NEAR(f.to_frame(contact).norm(), 0, 1e-15);
    const pm::Vec2 q(rng.uniform(-1, 1), rng.uniform(-1, 1));
    EXPECT_NEAR((f.to_body(f.to_frame(q)) - q).norm(), 0, 1e-14);
  }
}
