// The tabulated bound curve (pullbounds/tabulated_curve.h): conservative, close, periodic.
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
