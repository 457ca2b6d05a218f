// Break-it tests of the derived constants the proofs rest on, each against
// an independent computation (finite differences, dense sampling, a
// point-in-polygon test written here), and each showing that the constant is
// needed: a weaker one fails on the same cases.
//
// - moment_curvature_bound (mechanics/moment_curvature.h, docs/theory.md §9):
//   |d2 g / drho2| <= r (1 + r / D)^2 (attained where the point lies between
//   the contact and the COR on the frame's axis);
// - sin_range and sin_monotone (mechanics/sin_range.h);
// - the cell union's outward nudge (cells/cell_union.h): the chord of the
//   max of two lines in sin(rho), rounded outwards until its end values are
//   on the safe side in floating point;
// - cor_breakpoints (solve/cor_breakpoints.h): every omega at which the
//   rotation centre enters or leaves the COR region.

#include "cells/cell_union.h"
#include "mechanics/moment.h"
#include "mechanics/moment_curvature.h"
#include "mechanics/sin_range.h"
#include "pullbounds/angles.h"
#include "solve/cor_breakpoints.h"
#include "solve/frame_problem.h"
#include "support/random_cases.h"
#include "support/solver_test_names.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace {

using pullbounds::kPi;

// g along the circle the point travels as rho turns the frame: x(t) = r (cos t, sin t).
long double g_on_circle(double r, double t, double omega) {
  return pm::moment(r * std::cos(t), r * std::sin(t), omega).g;
}

TEST(MomentCurvature, BoundsTheSecondDerivativeAlongRhoAndItsCubicTermIsNeeded) {
  // Points at radius r around the contact, COR at x_r = -1/omega on the
  // frame's axis: the point keeps distance D = | |x_r| - r | from it on the
  // whole circle. Central second differences (step r 1e-4 rad, error
  // O(step^2 g'''') far below the margins asserted) at 400 t per case.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_ratio = 0.0, worst_without_cubic = 0.0;
  long cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double scale = std::pow(10.0, -3.0 + 6.0 * u(rng));
    const double r = scale * (0.1 + u(rng));
    // COR distances from far (D = 100 r) to close (D = r / 50), either side.
    const double D = r * std::pow(10.0, -1.7 + 3.7 * u(rng));
    const double xr = (u(rng) < 0.5 ? -1.0 : 1.0) * (u(rng) < 0.5 ? r + D : std::max(0.0, r - D));
    if (!(std::abs(xr) > 0.0)) continue;
    const double dist = std::abs(std::abs(xr) - r);
    const double omega = -1.0 / xr;
    const double bound = pm::moment_curvature_bound(r, dist);
    const double without_cubic = r * (1.0 + 2.0 * r / dist);
    const double step = 1e-4;
    for (int k = 0; k < 400; ++k) {
      const double t = 2 * kPi * k / 400.0;
      const long double d2 =
          (g_on_circle(r, t + step, omega) - 2.0L * g_on_circle(r, t, omega) + g_on_circle(r, t - step, omega)) /
          (static_cast<long double>(step) * step);
      const double a = static_cast<double>(std::fabs(d2));
      ASSERT_LE(a, bound * (1.0 + 1e-3) + 1e-6 * r) << "r " << r << " D " << dist << " t " << t;
      worst_ratio = std::max(worst_ratio, a / bound);
      worst_without_cubic = std::max(worst_without_cubic, a / without_cubic);
    }
    ++cases;
  }
  std::printf("moment curvature: %ld cases, max |g''| / bound %.3f, / bound without the r^3/D^2 term %.3f\n", cases,
              worst_ratio, worst_without_cubic);
  EXPECT_GT(cases, 300);
  EXPECT_GT(worst_ratio, 0.99);         // attained (t = 0 or pi with the COR beyond the point)
  EXPECT_GT(worst_without_cubic, 1.0);  // dropping the cubic term breaks it
}

TEST(SinRange, HoldsEverySampleAndIsAttainedOnRandomAndExtremeIntervals) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, double>> cases;
  for (int i = 0; i < 2000; ++i) {
    const double a = -10.0 + 20.0 * u(rng);
    cases.push_back({a, a + (2 * kPi - 1e-9) * std::pow(u(rng), 3.0)});
  }
  // Ends on the doubles nearest the extrema, and one ulp either side.
  for (double x : {0.5 * kPi, -0.5 * kPi, 1.5 * kPi, 2.5 * kPi})
    for (double e : {std::nextafter(x, -10.0), x, std::nextafter(x, 10.0)}) {
      cases.push_back({e, e + 0.1});
      cases.push_back({e - 0.1, e});
    }
  for (const auto& [a, b] : cases) {
    double lo, hi;
    pm::sin_range(a, b, lo, hi);
    double smin = 2.0, smax = -2.0;
    for (int k = 0; k <= 4000; ++k) {
      const double s = std::sin(k == 4000 ? b : a + (b - a) * k / 4000.0);  // a + (b - a) may round past b
      smin = std::min(smin, s);
      smax = std::max(smax, s);
    }
    ASSERT_LE(lo, smin) << a << " " << b;
    ASSERT_GE(hi, smax) << a << " " << b;
    // Attained: the dense samples come within their own spacing's reach.
    const double reach = 0.5 * std::pow((b - a) / 4000.0, 2) + 1e-15;
    EXPECT_LE(smin - lo, reach) << a << " " << b;
    EXPECT_LE(hi - smax, reach) << a << " " << b;
  }
}

TEST(SinMonotone, IsMonotoneWhereItSaysSoAndNotAcrossAnExtremum) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long monotone = 0, not_monotone = 0;
  for (int i = 0; i < 4000; ++i) {
    const double a = -10.0 + 20.0 * u(rng), b = a + (kPi - 1e-9) * u(rng);
    // Independently: an extremum pi/2 + k pi strictly inside (a, b), by the
    // sign of cos at the ends and in between.
    bool extremum = false;
    double prev = std::cos(a);
    for (int k = 1; k <= 2000 && !extremum; ++k) {
      const double c = std::cos(a + (b - a) * k / 2000.0);
      extremum = (c > 0) != (prev > 0) && k < 2000;
      prev = c;
    }
    if (pm::sin_monotone(a, b)) {
      ++monotone;
      EXPECT_FALSE(extremum) << a << " " << b;
    } else {
      ++not_monotone;
    }
  }
  EXPECT_GT(monotone, 100);
  EXPECT_GT(not_monotone, 100);
  // The nodes at +-pi/2 themselves: a cell starting or ending there is monotone.
  EXPECT_TRUE(pm::sin_monotone(0.5 * kPi, 0.5 * kPi + 0.1));
  EXPECT_TRUE(pm::sin_monotone(0.5 * kPi - 0.1, 0.5 * kPi));
  EXPECT_FALSE(pm::sin_monotone(0.5 * kPi - 0.1, 0.5 * kPi + 0.1));
}

// A random cell set on [-pi, pi] for the union tests.
pullbounds::CellSet random_cells(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  pullbounds::CellSet s;
  s.rho.push_back(-kPi);
  for (int i = 1; i < n; ++i) s.rho.push_back(-kPi + 2 * kPi * (i + 0.5 * (u(rng) - 0.5)) / n);
  s.rho.push_back(kPi);
  for (int c = 0; c < n; ++c) {
    const double k1 = 20.0 * (u(rng) - 0.5), k0 = 10.0 * (u(rng) - 0.5), gap = 3.0 * u(rng);
    s.upper.insert(s.upper.end(), {k0 + gap, k1});
    s.lower.insert(s.lower.end(), {k0 - gap, -k1});
    s.kind.push_back(pullbounds::CellKind::Affine);
    s.status.push_back(pullbounds::BoundStatus::Ok);
  }
  return s;
}

TEST(CellUnion, StaysAboveBothSetsInFloatingPointAndNeedsItsNudge) {
  // At every merged cell's ends (where the nudge makes the end values safe
  // in floating point) the union's line must be >= both sets' lines
  // (upper; <= lower) exactly as a consumer evaluates them, and inside the
  // cell within a few ulps of the magnitude. The plain chord (no nudge) is
  // computed here too: it falls below the max at some ends, which is what
  // the nudge is for.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long ends = 0, plain_below = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const pullbounds::CellSet a = random_cells(rng, 5 + trial % 40), b = random_cells(rng, 3 + trial % 23);
    const pullbounds::CellSet un = pullbounds::fit::unite_cells(a, b);
    ASSERT_TRUE(un.shape_error().empty());
    size_t ca = 0, cb = 0;
    for (size_t c = 0; c < un.size(); ++c) {
      const double x = un.rho[c], y = un.rho[c + 1];
      while (a.rho[ca + 1] <= x) ++ca;
      while (b.rho[cb + 1] <= x) ++cb;
      double s_lo, s_hi;
      pm::sin_range(x, y, s_lo, s_hi);
      for (const pullbounds::BoundSide side : {pullbounds::BoundSide::Upper, pullbounds::BoundSide::Lower}) {
        const double dir = side == pullbounds::BoundSide::Upper ? 1.0 : -1.0;
        for (double s : {s_lo, s_hi}) {
          const double la = a.line_at(side, ca, s), lb = b.line_at(side, cb, s), lu = un.line_at(side, c, s);
          ASSERT_GE(dir * lu, std::max(dir * la, dir * lb))
              << "cell " << c << " s " << s << " s_lo " << s_lo << " s_hi " << s_hi << " side " << dir << " union k "
              << un.side(side)[2 * c] << " " << un.side(side)[2 * c + 1] << " trial " << trial;
          ++ends;
        }
        // The plain chord through the max (min) at s_lo and s_hi.
        if (s_hi > s_lo) {
          const double m_lo = dir * std::max(dir * a.line_at(side, ca, s_lo), dir * b.line_at(side, cb, s_lo));
          const double m_hi = dir * std::max(dir * a.line_at(side, ca, s_hi), dir * b.line_at(side, cb, s_hi));
          const double k1 = (m_hi - m_lo) / (s_hi - s_lo), k0 = m_lo - k1 * s_lo;
          plain_below += dir * (k0 + k1 * s_lo) < dir * m_lo || dir * (k0 + k1 * s_hi) < dir * m_hi;
        }
        for (int q = 0; q < 8; ++q) {
          const double r = x + (y - x) * u(rng), s = std::sin(r);
          const double la = a.line_at(side, ca, s), lb = b.line_at(side, cb, s), lu = un.line_at(side, c, s);
          const double ulps = 8 * std::numeric_limits<double>::epsilon() * (1.0 + std::abs(la) + std::abs(lb));
          ASSERT_GE(dir * lu + ulps, std::max(dir * la, dir * lb)) << "cell " << c << " rho " << r;
        }
      }
    }
  }
  std::printf("cell union: %ld end values safe; the plain chord is below the max at %ld cells\n", ends, plain_below);
  EXPECT_GT(plain_below, 0);
}

// Point in polygon by crossings, written here (the COR-inside rule's region
// test, independent of geometry::contains and FrameProblem::cor_inside).
bool inside(const pg::Region& region, const pg::Vec2& p) {
  bool in = false;
  for (const auto& poly : region) {
    const auto& v = poly.vertices;
    for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
      if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
          p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x())
        in = !in;
  }
  return in;
}

TEST(CorBreakpoints, EveryCrossingOfTheRegionBoundaryIsABreakpoint) {
  // Dense scan of omega over the bisector bracket: wherever the rotation
  // centre (-1/omega, 0) (frame) changes sides of the region's boundary
  // between two scan points, a reported breakpoint lies between them.
  long crossings = 0, cases = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const pt::RandomCase rc = pt::random_case(seed, 60);
    const pm::SupportSet set = pt::support_set(rc, BoundClass{ClassKind::Exact, 1.0});
    for (double rho : {-2.5, -1.0, -0.2, 0.3, 1.2, 2.8}) {
      const ps::FrameProblem fp = ps::make_frame_problem(set, rho);
      const double w = fp.bracket_end(), lo = std::min(0.0, w), hi = std::max(0.0, w);
      const std::vector<double> bps = ps::cor_breakpoints(fp, lo, hi);
      ASSERT_TRUE(std::is_sorted(bps.begin(), bps.end()));
      const int n = 4000;
      bool prev_in = false;
      double prev_w = lo;
      for (int k = 1; k < n; ++k) {
        const double om = lo + (hi - lo) * k / n;
        const bool in = inside(set.cor_region, fp.frame.to_body({-1.0 / om, 0.0}));
        if (k > 1 && in != prev_in) {
          ++crossings;
          const bool found = std::any_of(bps.begin(), bps.end(), [&](double b) {
            return b >= prev_w - 1e-12 * (1 + std::abs(prev_w)) && b <= om + 1e-12 * (1 + std::abs(om));
          });
          EXPECT_TRUE(found) << "seed " << seed << " rho " << rho << ": crossing in [" << prev_w << ", " << om << "]";
        }
        prev_in = in;
        prev_w = om;
      }
      ++cases;
    }
  }
  std::printf("COR breakpoints: %ld cases, %ld crossings found by scanning, each reported\n", cases, crossings);
  EXPECT_GT(crossings, 50);
}

}  // namespace
