// Bound propagation (pullbounds/propagation.h) against closed-form solutions,
// the planner's first-order step against finite differences, and the path
// file reader's rules.
#include "support/cell_sets.h"
#include "pullbounds/cell_envelope.h"
#include "pullbounds/linear_bound.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"
#include "pullbounds/pull_step.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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

// ---- Certified curves: the continuous envelope of the cells (cell_envelope.h).

namespace {
using pullbounds::CellEnvelope;
using pullbounds::CertifiedCurve;

using RandomCells = pullbounds::CellSet;

// A ragged random cell set over [-pi, pi]: random widths, staircase jumps of
// both signs at the nodes, sine cells (k0 = 0) at the zeros of sin, tiny and
// huge magnitudes (scale).
RandomCells random_cells(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomCells c;
  std::vector<double> w(n);
  double total = 0.0;
  for (double& x : w) total += (x = 0.05 + u(rng));
  c.rho.push_back(-M_PI);
  for (int i = 0; i + 1 < n; ++i) c.rho.push_back(c.rho.back() + 2.0 * M_PI * w[i] / total);
  c.rho.push_back(M_PI);
  for (int i = 0; i < n; ++i) {
    const bool zero_end = std::abs(std::sin(c.rho[i])) < 1e-12 || std::abs(std::sin(c.rho[i + 1])) < 1e-12;
    const double k1 = scale * (u(rng) - 0.5) * 40.0;
    const double k0 = zero_end ? 0.0 : scale * (u(rng) - 0.5) * 20.0;
    const double gap = scale * u(rng) * 5.0;
    c.upper.insert(c.upper.end(), {k0 + gap, k1});
    c.lower.insert(c.lower.end(), {k0 - gap, k1});
    c.status.push_back(pullbounds::BoundStatus::Ok);
    c.kind.push_back(pullbounds::CellKind::Affine);
  }
  return c;
}

double cert_at(const std::vector<double>& cert, size_t cell, double r) { return cert[2 * cell] + cert[2 * cell + 1] * std::sin(r); }
}  // namespace

TEST(CellEnvelope, HoldsOnEveryCellIsContinuousAndWraps) {
  // E >= every cell's certificate on its whole cell (upper; <= for lower):
  // probed at the cell ends, one ulp inside and outside them, and at random
  // interior rho; continuous at every node (the one-ulp neighbours agree to
  // the slope times a few ulps); 2 pi periodic. Over 60 random sets at
  // scales 1e-3 .. 1e3.
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long probes = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double scale = std::pow(10.0, -3.0 + 6.0 * (trial % 7) / 6.0);
    const RandomCells c = random_cells(rng, 3 + trial * 7, scale);
    for (const auto side : {CellEnvelope::Side::Upper, CellEnvelope::Side::Lower}) {
      const bool upper = side == CellEnvelope::Side::Upper;
      const std::vector<double>& cert = upper ? c.upper : c.lower;
      const CellEnvelope e(c, side);
      ASSERT_FALSE(e.empty());
      const double sigma = upper ? 1.0 : -1.0;
      for (size_t k = 0; k + 1 < c.rho.size(); ++k) {
        std::vector<double> at{c.rho[k], c.rho[k + 1], std::nextafter(c.rho[k], 10.0), std::nextafter(c.rho[k + 1], -10.0)};
        for (int j = 0; j < 8; ++j) at.push_back(c.rho[k] + u(rng) * (c.rho[k + 1] - c.rho[k]));
        for (double r : at) {
          ++probes;
          ASSERT_GE(sigma * (e.value(r) - cert_at(cert, k, r)), 0.0)
              << "trial " << trial << " cell " << k << " rho " << r << " envelope " << e.value(r);
        }
        // Continuity at the right node (and across the wrap at pi).
        const double r = c.rho[k + 1];
        const double left = e.value(std::nextafter(r, -10.0));
        const double right = k + 2 < c.rho.size() ? e.value(std::nextafter(r, 10.0)) : e.value(-M_PI);
        EXPECT_NEAR(left, right, 1e-11 * scale + e.max_slope() * 1e-14) << "trial " << trial << " node " << k + 1;
      }
      for (int j = 0; j < 20; ++j) {
        const double r = -M_PI + 2.0 * M_PI * u(rng);
        EXPECT_NEAR(e.value(r + 2.0 * M_PI * 3), e.value(r), 1e-11 * scale + e.max_slope() * 1e-13);
        EXPECT_NEAR(e.value(r - 2.0 * M_PI), e.value(r), 1e-11 * scale + e.max_slope() * 1e-13);
      }
    }
  }
  EXPECT_GT(probes, 100000);
}

TEST(CellEnvelope, IsTheCellsThemselvesWhereTheyChain) {
  // Cells that agree at every node (a continuous staircase: here one sine
  // curve cut into cells) need no ramp: the envelope is the curve itself up
  // to its round-off allowance.
  std::vector<double> rho, cert;
  std::vector<int32_t> status;
  for (int i = 0; i <= 64; ++i) rho.push_back(-M_PI + 2.0 * M_PI * i / 64);
  rho.back() = M_PI;
  for (int i = 0; i < 64; ++i) {
    cert.insert(cert.end(), {0.0, -7.5});
    status.push_back(0);
  }
  const CellEnvelope e(pullbounds::testing::cells_of(rho, cert, status), CellEnvelope::Side::Upper);
  for (double r = -3.1; r < 3.1; r += 0.0137) {
    EXPECT_GE(e.value(r), -7.5 * std::sin(r));
    EXPECT_LE(e.value(r), -7.5 * std::sin(r) + 1e-10);
  }
}

TEST(CellEnvelope, RefusesMalformedCellsAndIsEmptyWithAnUncertifiedCell) {
  using pullbounds::testing::cells_of;
  const auto up = CellEnvelope::Side::Upper;
  std::vector<double> rho{-M_PI, 0.0, M_PI}, cert{0.0, 1.0, 0.0, 1.0};
  std::vector<int32_t> status{0, 0};
  EXPECT_NO_THROW(CellEnvelope(cells_of(rho, cert, status), up));
  EXPECT_THROW(CellEnvelope(cells_of({-M_PI}, {}, {}), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of(rho, {0.0, 1.0}, status), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of(rho, cert, {0}), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of({-M_PI, 1.0, 0.5}, cert, status), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of({-M_PI, 0.0, 3.0}, cert, status), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of(rho, {0.0, NAN, 0.0, 1.0}, status), up), std::invalid_argument);
  EXPECT_TRUE(CellEnvelope(cells_of(rho, cert, {0, 1}), up).empty());
}

TEST(CertifiedCurve, IsTheTighterOfFitAndCellsAndCoversTheOuterCellsToo) {
  // Upper fit 10 rad/m, inner cells 1, outer cells 2 (constant): the curve is
  // min(fit, cells) = 1 for a table dominating its inner cells, and
  // min(fit, max(inner, outer)) = 2 for one dominating the outer cells; an
  // uncertified outer cell leaves the fit alone (the inner cells do not bound
  // the continuous object). Lower mirrored with -10 / -1 / -2.
  BoundCurves c = curves(FourierSeries{{10.0}, {0.0}}, FourierSeries{{-10.0}, {0.0}});
  using pullbounds::testing::cells_of;
  c.cells = cells_of({-M_PI, 0.0, M_PI}, {1.0, 0.0, 1.0, 0.0}, {0, 0});
  c.cells.lower = {-1.0, 0.0, -1.0, 0.0};
  c.outer_cells = cells_of({-M_PI, -1.0, 1.0, M_PI}, {2.0, 0.0, 2.0, 0.0, 2.0, 0.0}, {0, 0, 0});
  c.outer_cells.lower = {-2.0, 0.0, -2.0, 0.0, -2.0, 0.0};
  auto check = [&](const BoundCurves& b, double expect) {
    const CertifiedCurve up(b, CertifiedCurve::Side::Upper), lo(b, CertifiedCurve::Side::Lower);
    for (double r : {-3.0, -1.0, 0.0, 0.5, 2.9, 7.0}) {
      EXPECT_NEAR(up.value(r), expect, 1e-9) << to_string(b.dominates) << " rho " << r;
      EXPECT_GE(up.value(r), expect);
      EXPECT_NEAR(lo.value(r), -expect, 1e-9) << to_string(b.dominates) << " rho " << r;
      EXPECT_LE(lo.value(r), -expect);
    }
  };
  check(c, 1.0);
  c.dominates = pullbounds::Dominates::Outer;
  check(c, 2.0);
  c.outer_cells.status[1] = pullbounds::BoundStatus::InfeasibleClass;
  check(c, 10.0);
  c.feasible = false;
  EXPECT_THROW(CertifiedCurve(c, CertifiedCurve::Side::Upper), pullbounds::EmptyClassError);
}

// ---- The piecewise-linear bound and its exact flow (linear_bound.h).

namespace {
using pullbounds::LinearBound;

// The bound a LinearBound must stay above: min(series, cell envelopes) for
// the upper side (the series exactly, not its tabulation), max for the lower.
double certified_target(const BoundCurves& c, const CertifiedCurve& cc, bool upper, double r) {
  const double f = (upper ? c.upper : c.lower).value(r);
  if (!cc.uses_cells()) return f;
  double e = cc.inner().value(r);
  if (!cc.outer().empty()) e = upper ? std::max(e, cc.outer().value(r)) : std::min(e, cc.outer().value(r));
  return upper ? std::min(f, e) : std::max(f, e);
}
}  // namespace

TEST(LinearBound, StaysOnTheSafeSideOfTheCertifiedCurveAndClose) {
  // Every contact and class of the shipped acrylic table (cells inner and
  // outer): at 3000 random rho per curve, plus every node and one ulp either
  // side, P is on the safe side of min(fit, envelopes) and, in the median,
  // within 1e-3 rad/m of it.
  const auto t = pullbounds::Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<double> excess;
  for (const auto& contact : t.objects().front().contacts)
    for (const auto& c : contact.classes) {
      if (!c.feasible) continue;
      for (const bool upper : {true, false}) {
        const auto side = upper ? LinearBound::Side::Upper : LinearBound::Side::Lower;
        const LinearBound lb(c, side);
        const CertifiedCurve cc(c, upper ? CertifiedCurve::Side::Upper : CertifiedCurve::Side::Lower);
        ASSERT_TRUE(lb.uses_cells());
        std::vector<double> at;
        for (int k = 0; k < 3000; ++k) at.push_back(u(rng));
        for (double r : c.cells.rho)
          for (double x : {r, std::nextafter(r, -10.0), std::nextafter(r, 10.0)}) at.push_back(x);
        for (double r : at) {
          const double gap = (upper ? 1.0 : -1.0) * (lb.value(r) - certified_target(c, cc, upper, r));
          ASSERT_GE(gap, 0.0) << c.class_key << (upper ? " upper" : " lower") << " rho " << r;
          excess.push_back(gap);
        }
      }
    }
  std::nth_element(excess.begin(), excess.begin() + static_cast<long>(excess.size() / 2), excess.end());
  const double median = excess[excess.size() / 2];
  std::printf("%zu probes: median excess of the linear bound over min(fit, cells) %.3g rad/m\n", excess.size(), median);
  EXPECT_LT(median, 1e-3);
}

// The distance int_a^b drho / P(rho) by adaptive Simpson on each piece of P
// (1/P is smooth on a piece): an independent check of the closed-form walk.
double simpson(const LinearBound& lb, double a, double b, double fa, double fm, double fb, double whole, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = 1.0 / lb.value(lm), frm = 1.0 / lb.value(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm), right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) <= 1e-15 * (1.0 + std::abs(whole)))
    return left + right + (left + right - whole) / 15.0;
  return simpson(lb, a, m, fa, flm, fm, left, depth - 1) + simpson(lb, m, b, fm, frm, fb, right, depth - 1);
}

double distance_between(const LinearBound& lb, double r0, double r1) {
  // Unwrapped r0 -> r1 (monotone path): split at every node crossed.
  const double lo = std::min(r0, r1), hi = std::max(r0, r1);
  std::vector<double> cuts{lo, hi};
  for (double turn = std::floor((lo + M_PI) / (2 * M_PI)); -M_PI + 2 * M_PI * turn <= hi; turn += 1)
    for (double x : lb.grid()) {
      const double y = x + 2 * M_PI * turn;
      if (y > lo && y < hi) cuts.push_back(y);
    }
  std::sort(cuts.begin(), cuts.end());
  double t = 0.0;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1], m = 0.5 * (a + b);
    if (!(b > a)) continue;
    const double fa = 1.0 / lb.value(a), fm = 1.0 / lb.value(m), fb = 1.0 / lb.value(b);
    t += simpson(lb, a, b, fa, fm, fb, (b - a) / 6.0 * (fa + 4.0 * fm + fb), 40);
  }
  return r1 >= r0 ? t : -t;
}

TEST(LinearBound, ExactFlowTravelsExactlyTheRequestedDistance) {
  // For the scalar autonomous ODE rho' = P(rho), the distance pulled from
  // rho0 to rho1 is int drho / P: computed independently by quadrature
  // over the walk's end point, it must equal the requested length (up to
  // the final safety move of ~1e-12 rad), from random rho (three turns),
  // over random lengths, both sides, both directions of motion, across +-pi.
  const auto t = pullbounds::Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), len(0.0, 0.3);
  double worst = 0.0;
  int runs = 0;
  for (size_t k = 0; k < t.objects().front().contacts.size(); k += 3)
    for (const auto& c : t.objects().front().contacts[k].classes)
      for (const auto side : {LinearBound::Side::Upper, LinearBound::Side::Lower}) {
        const LinearBound lb(c, side);
        for (int i = 0; i < 12; ++i) {
          const double r0 = u(rng) + 2.0 * M_PI * static_cast<double>(i % 3 - 1), L = len(rng);
          const double r1 = lb.advance(r0, L);
          // The safety move makes the end point up to ~1e-12 (1 + |rho|) further along
          // (upper) or back: measured in distance, that is tiny unless P ~ 0 there.
          const double nudge = 1e-12 * (1.0 + std::abs(r1));
          const double back = side == LinearBound::Side::Upper ? r1 - nudge : r1 + nudge;
          const double d = distance_between(lb, r0, back);
          const double err = std::abs(d - L) / (1.0 + L);
          worst = std::max(worst, err);
          EXPECT_LT(err, 1e-8) << "rho0 " << r0 << " length " << L << " -> " << r1 << ": quadrature " << d;
          ++runs;
        }
      }
  std::printf("%d flows: worst |quadrature distance - length| / (1 + length) %.3g\n", runs, worst);
}

TEST(LinearBound, RejectsBadInputAndEmptyClasses) {
  const BoundCurves c = curves(sine_curve(3.0), sine_curve(5.0));
  EXPECT_THROW(LinearBound(c, LinearBound::Side::Upper, 1000), std::invalid_argument);
  EXPECT_THROW(LinearBound(c, LinearBound::Side::Upper, 8), std::invalid_argument);
  const LinearBound lb(c, LinearBound::Side::Upper);
  EXPECT_FALSE(lb.uses_cells());
  EXPECT_THROW(lb.advance(0.3, -1.0), std::invalid_argument);
  EXPECT_THROW(lb.advance(NAN, 1.0), std::invalid_argument);
  EXPECT_EQ(lb.advance(0.3, 0.0), 0.3);
  BoundCurves empty = c;
  empty.feasible = false;
  EXPECT_THROW(LinearBound(empty, LinearBound::Side::Upper), pullbounds::EmptyClassError);
}
