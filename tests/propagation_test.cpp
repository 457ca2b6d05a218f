// Bound propagation (pullbounds/propagation.h) against closed-form solutions,
// the planner's first-order step against finite differences, and the path
// file reader's rules.
#include "pullbounds/propagation.h"
#include "pullbounds/pull_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

namespace {

using pullbounds::BoundCurves;
using pullbounds::FourierSeries;
using pullbounds::Segment;

// omega(rho) = -k sin(rho): rho' = -k sin rho has tan(rho/2) = tan(rho0/2) exp(-k s).
FourierSeries sine_curve(double k) {
  FourierSeries f;
  f.a = {0.0, 0.0};
  f.b = {0.0, -k};
  return f;
}

double sine_solution(double rho0, double k, double s) { return 2.0 * std::atan(std::tan(0.5 * rho0) * std::exp(-k * s)); }

BoundCurves curves(const FourierSeries& upper, const FourierSeries& lower) {
  BoundCurves c;
  c.class_key = "test";
  c.feasible = true;
  c.upper = upper;
  c.lower = lower;
  return c;
}

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

TEST(Propagation, MatchesTheClosedFormOverManyHeadings) {
  const double ku = 6.0, kl = 14.0;
  const BoundCurves c = curves(sine_curve(ku), sine_curve(kl));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> heading(-4.0, 4.0), length(0.0, 0.05);
  std::vector<Segment> path;
  for (int i = 0; i < 60; ++i) path.push_back({length(rng), heading(rng)});
  const double theta0 = 0.3;
  pullbounds::PropagationOptions fine;
  fine.tolerance = 1e-11;
  const auto out = pullbounds::propagate_bounds(c, {0.1, -0.2}, {theta0 - 0.2, theta0 + 0.1}, path, fine);
  // At the default tolerance the bounds are widened by their error estimates: safe side only.
  const auto coarse = pullbounds::propagate_bounds(c, {0.1, -0.2}, {theta0 - 0.2, theta0 + 0.1}, path);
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
  const auto out = pullbounds::propagate_bounds(curves(up, lo), {0, 0}, {0.0, 0.0}, path);
  EXPECT_NEAR(out.final_bounds().upper, 10.0, 1e-12);
  EXPECT_NEAR(out.final_bounds().lower, -6.0, 1e-12);
}

TEST(Propagation, SplittingASegmentDoesNotChangeTheResult) {
  const BoundCurves c = curves(sine_curve(9.0), sine_curve(20.0));
  pullbounds::PropagationOptions fine;
  fine.tolerance = 1e-11;
  const auto one = pullbounds::propagate_bounds(c, {0, 0}, {1.0, 2.0}, {{0.3, 0.4}}, fine);
  std::vector<Segment> many(30, Segment{0.01, 0.4});
  const auto split = pullbounds::propagate_bounds(c, {0, 0}, {1.0, 2.0}, many, fine);
  EXPECT_NEAR(one.final_bounds().lower, split.final_bounds().lower, 1e-8);
  EXPECT_NEAR(one.final_bounds().upper, split.final_bounds().upper, 1e-8);
}

TEST(Propagation, TighterToleranceConvergesToTheSameAnswer) {
  const BoundCurves c = curves(sine_curve(30.0), sine_curve(45.0));
  const std::vector<Segment> path{{0.2, -1.0}, {0.15, 2.0}};
  pullbounds::PropagationOptions loose, tight;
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

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(PathFile, ReadsSegmentsAndRejectsBadLines) {
  const auto ok = pullbounds::read_path_csv(write_file("p1.csv", "d,phi\n# comment\n0.01,0.5\n\n0.02, -1e-1\n"));
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[1].length, 0.02);
  EXPECT_EQ(ok[1].heading, -0.1);
  auto message = [](const std::string& path) {
    try {
      pullbounds::read_path_csv(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string neg = write_file("p2.csv", "0.01,0\n-0.5,1\n");
  EXPECT_EQ(message(neg), neg + ":2: d = -0.5: segment lengths must be >= 0 (metres)");
  const std::string cols = write_file("p3.csv", "0.01,0,3\n");
  EXPECT_EQ(message(cols), cols + ":1: expected two columns 'd,phi' (metres, radians)");
  const std::string word = write_file("p4.csv", "0.01,north\n");
  EXPECT_EQ(message(word), word + ":1: '0.01,north' is not two numbers 'd,phi'");
  const std::string empty = write_file("p5.csv", "# nothing\n");
  EXPECT_EQ(message(empty), empty + ": no segments (expected lines 'd,phi')");
}

TEST(PathFile, PolylineGivesLengthsAndHeadings) {
  const auto s = pullbounds::segments_from_polyline({{0, 0}, {0.03, 0.04}, {0.03, 0.04}, {0.03, 0.0}});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].length, 0.05);
  EXPECT_DOUBLE_EQ(s[0].heading, std::atan2(0.04, 0.03));
  EXPECT_EQ(s[1].length, 0.0);
  EXPECT_EQ(s[1].heading, s[0].heading);
  EXPECT_DOUBLE_EQ(s[2].heading, -M_PI / 2);
}

}  // namespace

namespace {

// The tabulated curve is on the safe side of its series everywhere (upper
// above, lower below), within its certified margin of it, periodic, and its
// slope follows the series' away from the kinks.
TEST(TabulatedCurve, IsConservativeCloseAndPeriodic) {
  const pullbounds::Table t = pullbounds::Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> any(-20.0, 20.0);
  for (size_t k = 0; k < 8; k += 3)
    for (const std::string& cls : t.class_keys()) {
      const auto& c = t.curves("acrylic", k, cls);
      const pullbounds::TabulatedCurve up(c.upper, pullbounds::TabulatedCurve::Side::Upper);
      const pullbounds::TabulatedCurve lo(c.lower, pullbounds::TabulatedCurve::Side::Lower);
      EXPECT_LT(up.margin(), 1e-6);
      for (int i = 0; i < 20000; ++i) {
        const double r = any(rng);
        const double su = c.upper.value(r), sl = c.lower.value(r);
        const double tu = up.value(r), tl = lo.value(r);
        ASSERT_GE(tu, su) << cls << " " << r;
        ASSERT_LE(tl, sl) << cls << " " << r;
        ASSERT_LE(tu - su, 2 * up.margin()) << r;
        ASSERT_LE(sl - tl, 2 * lo.margin()) << r;
        EXPECT_NEAR(up.value(r + 2 * M_PI), tu, 1e-9);
        const double wrapped = std::remainder(r, 2 * M_PI);
        if (std::abs(wrapped) > 0.01 && std::abs(std::abs(wrapped) - M_PI) > 0.01) {
          double d = 0;
          up.evaluate(r, d);
          EXPECT_NEAR(d, c.upper.derivative(r), 1e-3 * (1 + std::abs(d))) << r;
        }
      }
      // One-sided slopes at the kink rho = 0 are kept (not smoothed away).
      double dr = 0, dl = 0;
      up.evaluate(1e-9, dr);
      up.evaluate(-1e-9, dl);
      EXPECT_NEAR(dr - dl, c.upper.kink_zero, 1e-3 * (1 + std::abs(c.upper.kink_zero)));
    }
}

TEST(TabulatedCurve, RejectsACellCountThatIsNotAPowerOfTwo) {
  EXPECT_THROW(pullbounds::TabulatedCurve(sine_curve(1.0), pullbounds::TabulatedCurve::Side::Upper, 1000),
               std::invalid_argument);
}

}  // namespace
