// The outer relaxation's moment bounds on a box and their Taylor form (outer/cell_moment.h).
#include "config/config.h"
#include "geometry/discretize.h"
#include "outer/cell_moment.h"
#include "mechanics/moment.h"
#include "outer/outer_cells.h"
#include "model/object_model.h"
#include "solve/fast_solver.h"
#include "outer/outer_envelope.h"
#include "outer/outer_reference.h"
#include "outer/outer_solver.h"
#include "support/random_cases.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include "support/solver_test_names.h"

namespace {

// The zeroth-order box bound and the first-order Taylor bound of
// cell_moment.h, directly: random boxes (some holding the COR), omegas from
// 1e-9 (|x_r| = 1e9 box sizes: cancellation) to the COR inside the box,
// random points of the box.
TEST(CellMoment, BoxAndTaylorBoundsHoldAtRandomPoints) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double cx = 2 * u(rng) - 1, cy = 2 * u(rng) - 1, half = std::pow(10.0, -4 * u(rng));
    const pm::Box box{cx - half, cx + half, cy - half, cy + half};
    double omega;
    switch (trial % 4) {
      case 0: omega = -1.0 / (cx + half * (2 * u(rng) - 1)); break;  // x_r over the box's x range
      case 1: omega = (u(rng) < 0.5 ? -1 : 1) * std::pow(10.0, -9 * u(rng)); break;
      case 2: omega = (u(rng) < 0.5 ? -1 : 1) * std::pow(10.0, 3 * u(rng)); break;
      default: omega = 0.0;
    }
    const pm::MomentRange range = pm::box_moment_range(box, omega);
    // Taylor about the centre, where the box keeps a distance from the COR.
    const double xr = omega == 0.0 ? INFINITY : -1.0 / omega;
    const double d_min = omega == 0.0 ? INFINITY : pm::box_to_axis_segment(box, xr, xr);
    const double h = pm::moment_hessian_bound(std::hypot(std::abs(cx) + half, std::abs(cy) + half), d_min);
    const pm::MomentGradient c = d_min > 0 ? pm::moment_gradient(cx, cy, omega) : pm::MomentGradient{0, 0, 0};
    for (int k = 0; k < 20; ++k) {
      const double x = box.xlo + u(rng) * 2 * half, y = box.ylo + u(rng) * 2 * half;
      const double g = pm::moment(x, y, omega).g;
      const double scale = 1e-12 * (1 + std::abs(g));
      EXPECT_LE(g, range.hi + scale) << "box at " << cx << "," << cy << " half " << half << " omega " << omega;
      EXPECT_GE(g, range.lo - scale) << "box at " << cx << "," << cy << " half " << half << " omega " << omega;
      if (std::isfinite(h)) {
        const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        const double lin = c.g + c.gx * (x - cx) + c.gy * (y - cy);
        EXPECT_LE(std::abs(g - lin), 0.5 * h * d2 + scale) << "Taylor, omega " << omega;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 60000);
}

}  // namespace
