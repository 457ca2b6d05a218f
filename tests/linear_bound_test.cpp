// The piecewise-linear bound and its exact flow (pullbounds/linear_bound.h).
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

// The bound a LinearBound must stay above: min(series, cell envelopes) for
// the upper side (the series exactly, not its tabulation), max for the lower.
double certified_target(const BoundCurves& c, const CertifiedCurve& cc, bool upper, double r) {
  const double f = (upper ? c.upper : c.lower).value(r);
  if (!cc.uses_cells()) return f;
  double e = cc.inner().value(r);
  if (!cc.outer().empty()) e = upper ? std::max(e, cc.outer().value(r)) : std::min(e, cc.outer().value(r));
  return upper ? std::min(f, e) : std::max(f, e);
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

}  // namespace
