// Bound propagation (pullbounds/propagation.h) against closed-form solutions.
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

double sine_solution(double rho0, double k, double s) { return 2.0 * std::atan(std::tan(0.5 * rho0) * std::exp(-k * s)); }

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

TEST(Propagation, MatchesTheClosedFormOverManyHeadings) {
  const double ku = 6.0, kl = 14.0;
  const BoundCurves c = curves(sine_curve(ku), sine_curve(kl));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> heading(-4.0, 4.0), length(0.0, 0.05);
  std::vector<Segment> path;
  for (int i = 0; i < 60; ++i) path.push_back({length(rng), heading(rng)});
  const double theta0 = 0.3;
  pullbounds::PropagationOptions fine, dp;
  fine.rates = dp.rates = pullbounds::Rates::Fits;
  fine.tolerance = 1e-11;
  const auto out = pullbounds::propagate_bounds(c, {0.1, -0.2}, {theta0 - 0.2, theta0 + 0.1}, path, fine);
  // At the default tolerance the bounds are widened by their error estimates: safe side only.
  const auto coarse = pullbounds::propagate_bounds(c, {0.1, -0.2}, {theta0 - 0.2, theta0 + 0.1}, path, dp);
  // The exact flow of the piecewise-linear bound (Rates::Certified, no cells
  // here: the fit's chords lifted by M2 w^2 / 8): safe side, close.
  const auto exact = pullbounds::propagate_bounds(c, {0.1, -0.2}, {theta0 - 0.2, theta0 + 0.1}, path);
  ASSERT_EQ(out.nodes.size(), path.size() + 1);
  double u = theta0 + 0.1, l = theta0 - 0.2, x = 0.1, y = -0.2, s = 0;
  for (size_t i = 0; i < path.size(); ++i) {
    // Closed form per segment in rho = theta - phi + pi, kept on the unwrapped branch.
    const double shift = M_PI - path[i].heading;
    auto advance = [&](double theta, double k) {
      const double rho0 = wrap(theta + shift);
      return theta + (sine_solution(rho0, k, path[i].length) - rho0);
    };
    u = advance(u, ku);
    l = advance(l, kl);
    x += path[i].length * std::cos(path[i].heading);
    y += path[i].length * std::sin(path[i].heading);
    s += path[i].length;
    const auto& n = out.nodes[i + 1];
    EXPECT_NEAR(n.bounds.upper, u, 1e-8) << i;
    EXPECT_NEAR(n.bounds.lower, l, 1e-8) << i;
    const auto& m = coarse.nodes[i + 1].bounds;
    EXPECT_GE(m.upper, u - 1e-12) << i;
    EXPECT_LE(m.lower, l + 1e-12) << i;
    EXPECT_LT(m.upper - u, 1e-5) << i;
    EXPECT_LT(l - m.lower, 1e-5) << i;
    const auto& e = exact.nodes[i + 1].bounds;
    EXPECT_GE(e.upper, u - 1e-12) << i;
    EXPECT_LE(e.lower, l + 1e-12) << i;
    EXPECT_LT(e.upper - u, 1e-4) << i;
    EXPECT_LT(l - e.lower, 1e-4) << i;
    EXPECT_NEAR(n.x, x, 1e-14);
    EXPECT_NEAR(n.y, y, 1e-14);
    EXPECT_NEAR(n.s, s, 1e-14);
  }
  EXPECT_GT(out.steps, 0);
}

TEST(Propagation, ConstantRateIsExactAndAnglesStayUnwrapped) {
  FourierSeries up, lo;
  up.a = {2.5};
  up.b = {0.0};
  lo.a = {-1.5};
  lo.b = {0.0};
  // 40 segments of 0.1 m: u gains 10 rad, far past any wrap.
  const std::vector<Segment> path(40, Segment{0.1, 1.0});
  for (const auto rates : {pullbounds::Rates::Fits, pullbounds::Rates::Certified}) {
    pullbounds::PropagationOptions o;
    o.rates = rates;
    const auto out = pullbounds::propagate_bounds(curves(up, lo), {0, 0}, {0.0, 0.0}, path, o);
    EXPECT_NEAR(out.final_bounds().upper, 10.0, 1e-9) << to_string(rates);
    EXPECT_NEAR(out.final_bounds().lower, -6.0, 1e-9) << to_string(rates);
    EXPECT_GE(out.final_bounds().upper, 10.0 - 1e-12) << to_string(rates);
    EXPECT_LE(out.final_bounds().lower, -6.0 + 1e-12) << to_string(rates);
  }
}

TEST(Propagation, SplittingASegmentDoesNotChangeTheResult) {
  const BoundCurves c = curves(sine_curve(9.0), sine_curve(20.0));
  pullbounds::PropagationOptions fine;
  fine.rates = pullbounds::Rates::Fits;
  fine.tolerance = 1e-11;
  const auto one = pullbounds::propagate_bounds(c, {0, 0}, {1.0, 2.0}, {{0.3, 0.4}}, fine);
  std::vector<Segment> many(30, Segment{0.01, 0.4});
  const auto split = pullbounds::propagate_bounds(c, {0, 0}, {1.0, 2.0}, many, fine);
  EXPECT_NEAR(one.final_bounds().lower, split.final_bounds().lower, 1e-8);
  EXPECT_NEAR(one.final_bounds().upper, split.final_bounds().upper, 1e-8);
  // The exact flow too (each segment's result is moved by ~1e-12 to its safe side).
  const auto a = pullbounds::propagate_bounds(c, {0, 0}, {1.0, 2.0}, {{0.3, 0.4}});
  const auto b = pullbounds::propagate_bounds(c, {0, 0}, {1.0, 2.0}, many);
  EXPECT_NEAR(a.final_bounds().lower, b.final_bounds().lower, 1e-10);
  EXPECT_NEAR(a.final_bounds().upper, b.final_bounds().upper, 1e-10);
}

TEST(Propagation, TighterToleranceConvergesToTheSameAnswer) {
  const BoundCurves c = curves(sine_curve(30.0), sine_curve(45.0));
  const std::vector<Segment> path{{0.2, -1.0}, {0.15, 2.0}};
  pullbounds::PropagationOptions loose, tight;
  loose.rates = tight.rates = pullbounds::Rates::Fits;
  loose.tolerance = 1e-6;
  tight.tolerance = 1e-12;
  const auto a = pullbounds::propagate_bounds(c, {0, 0}, {0.0, 0.5}, path, loose);
  const auto b = pullbounds::propagate_bounds(c, {0, 0}, {0.0, 0.5}, path, tight);
  EXPECT_NEAR(a.final_bounds().upper, b.final_bounds().upper, 1e-5);
  EXPECT_GT(b.steps, a.steps);
}

TEST(Propagation, RejectsBadInput) {
  BoundCurves empty;
  empty.class_key = "fraction_0.5";
  EXPECT_THROW(pullbounds::propagate_bounds(empty, {0, 0}, {0, 0}, {{0.1, 0}}), std::invalid_argument);
  const BoundCurves c = curves(sine_curve(1), sine_curve(1));
  EXPECT_THROW(pullbounds::propagate_bounds(c, {0, 0}, {0.2, 0.1}, {{0.1, 0}}), std::invalid_argument);
  EXPECT_THROW(pullbounds::propagate_bounds(c, {0, 0}, {0, 0}, {{-0.1, 0}}), std::invalid_argument);
  EXPECT_THROW(pullbounds::propagate_bounds(c, {NAN, 0}, {0, 0}, {{0.1, 0}}), std::invalid_argument);
}

}  // namespace
