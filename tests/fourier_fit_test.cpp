// The Fourier fits (fit/fourier_fit.h, fit/sweep_fits.h): exact recovery, conservative domination.
#include "config/config.h"
#include "fit/sweep_fits.h"
#include "support/cell_sets.h"
#include "fit/fourier_fit.h"
#include "solve/fast_solver.h"
#include "model/object_model.h"
#include "pullbounds/table.h"
#include "pullbounds/table_diff.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/h5io.h"
#include "pullbounds_internal/sha256.h"
#include "pullbounds_internal/table_digest.h"
#include "sweep/sweep.h"
#include "table/sweep_file.h"
#include "table/table_writer.h"

#include "support/smoke_fixtures.h"

#include "support/option_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace pullbounds;

namespace {

using namespace pullbounds::testing::smoke_fixtures;

TEST(Fit, LeastSquaresRecoversAnExactSeries) {
  std::vector<double> rho, y;
  for (int i = 0; i < 101; ++i) {
    rho.push_back(-M_PI + 2 * M_PI * i / 100);
    y.push_back(0.3 + 2 * std::cos(rho.back()) - 1.5 * std::sin(3 * rho.back()));
  }
  config::FitOptions o;
  o.method = config::FitMethod::LeastSquares;
  o.tolerance = 1e-9;
  const auto f = fit::fit_curve(rho, y, rho, y, fit::Side::Upper, o);
  ASSERT_TRUE(f.usable()) << fit::to_string(f.status) << ": " << f.message;
  EXPECT_EQ(f.series.order(), 3);
  EXPECT_NEAR(f.series.a[1], 2.0, 1e-12);
  EXPECT_NEAR(f.series.b[3], -1.5, 1e-12);
}

// A curve with the corners of the real bounds: slope -30 left of 0 and -8
// right of it (and corners at +-pi). The conservative fit must be safe on a
// fine grid, vanish at 0, and recover the slope jump through kink_zero; a
// pure series cannot be safe and vanish at once.
TEST(Fit, ConservativeFitCapturesTheKinkAtTheEquilibrium) {
  auto curve = [](double r) {
    const double s = std::sin(r), h = std::abs(std::sin(0.5 * r));
    return -19.0 * s + 22.0 * h - 9.0 * std::abs(std::cos(0.5 * r)) + 9.0 + 0.7 * std::sin(2 * r) * h;
  };
  std::vector<double> rho, y, rc, yc;
  for (int i = 0; i <= 200; ++i) {
    rho.push_back(-M_PI + 2 * M_PI * i / 200);
    y.push_back(curve(rho.back()));
  }
  for (int i = 0; i <= 800; ++i) {
    rc.push_back(-M_PI + 2 * M_PI * i / 800);
    yc.push_back(curve(rc.back()));
  }
  config::FitOptions o;
  o.tolerance = 0.05;
  o.max_order = 12;
  const auto f = fit::fit_curve(rho, y, rc, yc, fit::Side::Upper, o);
  ASSERT_TRUE(f.usable()) << fit::to_string(f.status) << ": " << f.message;
  EXPECT_TRUE(f.safe());
  EXPECT_TRUE(f.within_tolerance);
  EXPECT_LT(std::abs(f.series.value(0.0)), 1e-12);
  for (int i = -20000; i <= 20000; ++i) {
    const double r = M_PI * i / 20000.0;
    EXPECT_GE(f.series.value(r), curve(r) - 2e-3) << r;
  }
  // One-sided slopes at 0 of the fit: d/drho (kink_zero |sin(rho/2)|) jumps by kink_zero.
  const double h = 1e-7;
  const double jump = (f.series.value(h) - f.series.value(0)) / h - (f.series.value(0) - f.series.value(-h)) / h;
  EXPECT_NEAR(jump, 22.0, 0.5);
  EXPECT_NEAR(f.series.kink_zero, 22.0, 0.5);
}

TEST(Fit, ConservativeFitsStayOnTheSafeSideOfEveryCheckPoint) {
  const auto& r = full_sweep();
  const int factor = r.check_factor;
  int fitted = 0;
  for (const auto& t : r.tasks) {
    if (t.status.front() != BoundStatus::Ok) continue;
    std::vector<double> lo, hi;
    for (size_t j = 0; j < t.omega_lo.size(); j += static_cast<size_t>(factor)) {
      lo.push_back(t.omega_lo[j]);
      hi.push_back(t.omega_hi[j]);
    }
    const auto up = fit::fit_curve(smoke().rho, hi, r.rho_dense, t.omega_hi, fit::Side::Upper, smoke().fit);
    const auto dn = fit::fit_curve(smoke().rho, lo, r.rho_dense, t.omega_lo, fit::Side::Lower, smoke().fit);
    ASSERT_TRUE(up.usable() && dn.usable());
    for (size_t j = 0; j < r.rho_dense.size(); ++j) {
      EXPECT_GE(up.series.value(r.rho_dense[j]), t.omega_hi[j] - 1e-9);
      EXPECT_LE(dn.series.value(r.rho_dense[j]), t.omega_lo[j] + 1e-9);
    }
    EXPECT_LE(up.max_violation_check, 1e-9);
    // The equilibrium is kept exactly.
    EXPECT_LT(std::abs(up.series.value(0.0)), 1e-12);
    EXPECT_LT(std::abs(dn.series.value(0.0)), 1e-12);
    ++fitted;
  }
  EXPECT_GT(fitted, 10);
}

TEST(Fit, EquilibriumWeightTightensTheFitNearTheEquilibriumAndStaysProven) {
  // A synthetic upper-bound curve shaped like the exact class's: y = -k sin(rho)
  // near the equilibrium and steep steps of height H at |rho| = 2 (a COR
  // passing a support point). Cells: exact (k1 = -k) for |rho| < 1.5, where y
  // is -k sin(rho) to 1e-10; elsewhere the max of y over the cell plus 1e-3.
  // So near 0 the cells are tight and what is left is the fit's own error
  // (the steps' ringing): the weighted fit's mean relative error on [1, 45]
  // degrees (log-spaced, where the distance to convergence is decided) must
  // be below 0.8 of the plain least-squares one's (measured 0.5-0.72: the
  // ringing is only moved, K = 30 is the limit), and both must be proven over
  // every cell.
  auto sigmoid = [](double x) { return 1.0 / (1.0 + std::exp(-x)); };
  for (double k : {5.0, 20.0})
    for (double H : {10.0, 30.0}) {
      auto y_of = [&](double r) {
        return -k * std::sin(r) + H * (sigmoid((r - 2.0) / 0.02) + sigmoid((-r - 2.0) / 0.02));
      };
      std::vector<double> rho, y, cell_rho, cell_cert;
      std::vector<int32_t> status;
      for (int i = 0; i <= 200; ++i) rho.push_back(-M_PI + 2.0 * M_PI * i / 200.0);
      rho.back() = M_PI;
      for (double r : rho) y.push_back(y_of(r));
      for (int i = 0; i <= 800; ++i) cell_rho.push_back(-M_PI + 2.0 * M_PI * i / 800.0);
      cell_rho.back() = M_PI;
      cell_rho[400] = 0.0;
      for (int c = 0; c < 800; ++c) {
        const double a = cell_rho[c], b = cell_rho[c + 1];
        if (std::max(std::abs(a), std::abs(b)) < 1.5) {
          cell_cert.insert(cell_cert.end(), {a == 0.0 || b == 0.0 ? 0.0 : 1e-10, -k});
        } else {
          double m = -1e300;
          for (int j = 0; j <= 64; ++j) m = std::max(m, y_of(a + (b - a) * j / 64.0));
          cell_cert.insert(cell_cert.end(), {m + 1e-3, 0.0});
        }
        status.push_back(0);
      }
      const CellSet cells = pullbounds::testing::cells_of(cell_rho, cell_cert, status);
      double err[2];
      for (int weighted = 0; weighted < 2; ++weighted) {
        fit::FitOptions o;
        o.equilibrium_weight = weighted ? 0.1 : 0.0;
        const auto f = fit::fit_curve(rho, y, rho, y, fit::Side::Upper, o, &cells);
        ASSERT_TRUE(f.usable()) << fit::to_string(f.status) << ": " << f.message;
        double sum = 0;
        for (int j = 0; j < 40; ++j) {
          const double r = (M_PI / 180.0) * std::pow(45.0, j / 39.0);
          sum += std::abs(f.series.value(r) - y_of(r)) / std::abs(y_of(r));
        }
        err[weighted] = sum / 40;
      }
      EXPECT_LT(err[1], 0.8 * err[0]) << "k " << k << " H " << H << ": relative error plain " << err[0]
                                      << ", weighted " << err[1];
    }
}

TEST(Fit, OptionsValidateThemselves) {
  EXPECT_TRUE(fit::FitOptions{}.validate().empty());
  fit::FitOptions o;
  o.tolerance = -1;
  o.min_order = 40;
  o.max_order = 30;
  o.check_factor = 0;
  o.equilibrium_weight = -0.5;
  EXPECT_TRUE(pullbounds::testing::BreaksExactly(o.validate(), {"FitOptions::tolerance = -1: must be > 0 rad/m",
                                                                  "FitOptions::min_order = 40: must be <= max_order (30)",
                                                                  "FitOptions::check_factor = 0: must be in 1..64",
                                                                  "FitOptions::equilibrium_weight = -0.5: must be in [0, 100]"}));
  const std::vector<double> rho{-1, 0, 1}, y{0, 0, 0};
  EXPECT_THROW(fit::fit_curve(rho, y, rho, y, fit::Side::Upper, o), std::invalid_argument);
}

}  // namespace
