#include "geometry/random.h"
#include "mechanics/moment.h"
#include "mechanics/moment_curvature.h"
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

// turned_arc_box must hold the exact arc from (x, y) turned by d (either
// way), checked against the arc sampled in long double from the point's own
// angle (atan2l, cosl, sinl: an independent route), at the hard spots: ends
// on or a few ulps off an axis, d tiny and close to pi/2, radii from 1e-9
// to 1e9. The box may be larger than the arc's, by its padding only.
TEST(TurnedArcBox, HoldsTheExactArcAndIsTight) {
  pullbounds::geometry::Random rng(11);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const double r = std::pow(10.0, rng.uniform(-9.0, 9.0));
    double t = rng.uniform(-M_PI, M_PI);
    if (i % 4 == 1) t = std::round(t / (0.5 * M_PI)) * 0.5 * M_PI;                    // on an axis
    if (i % 4 == 2) t = std::nextafter(std::round(t / (0.5 * M_PI)) * 0.5 * M_PI, 9.0);  // an ulp off
    const double d = i % 5 == 0 ? std::pow(10.0, rng.uniform(-12.0, -3.0))
                                : (i % 5 == 1 ? 0.5 * M_PI * (1.0 - 1e-9) : rng.uniform(1e-3, 1.5));
    const double x = r * std::cos(t), y = r * std::sin(t);
    const bool ccw = i % 2 == 0;
    const double r_up = pm::norm_up(x, y);
    const pm::Box b = pm::turned_arc_box(x, y, std::cos(d), std::sin(d), ccw, r_up);
    const long double t0 = std::atan2((long double)y, (long double)x), rl = std::hypot((long double)x, (long double)y);
    long double xlo = 1e300L, xhi = -1e300L, ylo = 1e300L, yhi = -1e300L;
    const int samples = 500;
    for (int k = 0; k <= samples; ++k) {
      const long double a = t0 + (ccw ? 1 : -1) * (long double)d * k / samples;
      const long double px = rl * std::cos(a), py = rl * std::sin(a);
      xlo = std::min(xlo, px), xhi = std::max(xhi, px), ylo = std::min(ylo, py), yhi = std::max(yhi, py);
      ASSERT_LE(b.xlo, px) << "r " << r << " t " << t << " d " << d;
      ASSERT_GE(b.xhi, px) << "r " << r << " t " << t << " d " << d;
      ASSERT_LE(b.ylo, py) << "r " << r << " t " << t << " d " << d;
      ASSERT_GE(b.yhi, py) << "r " << r << " t " << t << " d " << d;
      ++checked;
    }
    // Not looser than the sampled extremes by more than the padding plus what
    // the sampling can miss of an extreme between two samples (r (d / samples)^2 / 2).
    const double slack = 16.0 * std::numeric_limits<double>::epsilon() * r_up + r * d * d / (samples * samples);
    EXPECT_LE(xlo - b.xlo, slack);
    EXPECT_LE(b.xhi - xhi, slack);
    EXPECT_LE(ylo - b.ylo, slack);
    EXPECT_LE(b.yhi - yhi, slack);
  }
  EXPECT_GT(checked, 1000000);
}
