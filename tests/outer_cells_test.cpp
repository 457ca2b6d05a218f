// The region cells of the continuous object (outer/outer_cells.h) and the outer cells (outer/outer_envelope.h).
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

#include "support/outer_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include "support/solver_test_names.h"

namespace {

using namespace pullbounds::testing::outer_fixtures;

// Outer cells as tables store them (outer/outer_envelope.h): inner solves of
// grids h and h/2 at random rho of every cell, and at rho log-uniform down to
// 1e-7 next to the zeros of sin (the sine cells), lie inside; the cells
// touching rho = 0 and +-pi vanish there (k0 = 0). The fraction class has no
// inner model inside it, so a member of the continuum class is checked
// instead: the uniform density of the whole region (CoP = its centroid),
// whose rotation rate comes from a fine quadrature grid (h / 16).
TEST(OuterCells, InnerSolvesAndUniformDensityStayInsideUpToTheZeros) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> rho;
  for (int j = 0; j <= 12; ++j) rho.push_back(-M_PI + 2 * M_PI * j / 12);
  long checked = 0, uniform_checked = 0, sine_cells = 0;
  double worst_ratio = 0.0;  // sine upper / inner omega_hi next to rho = 0 (tightness, printed)
  auto random_rho = [&](size_t c, const pullbounds::CellSet& oc) {
    std::vector<double> r;
    const double a = oc.rho[c], b = oc.rho[c + 1];
    for (int k = 0; k < 3; ++k) r.push_back(a + u(rng) * (b - a));
    for (double z : {-M_PI, 0.0, M_PI})
      for (double side : {-1.0, 1.0}) {
        const double x = z + side * std::pow(10.0, -7.0 + 6.0 * u(rng));
        if (x > a && x < b) r.push_back(x);
      }
    return r;
  };
  for (const auto& [seed, scale] : {std::pair{81u, 1.0}, std::pair{82u, 1e-3}, std::pair{83u, 1e3}}) {
    const pt::RandomCase rc = pt::random_case(seed, 40);
    {
      Object o = scaled(rc, scale);
      for (const BoundClass& bc : {kExact, kPeshkin}) {
        const pm::SupportSet coarse = inner_set(o, bc, 1), fine = inner_set(o, bc, 2);
        std::vector<double> lo(rho.size() - 1, 0.0), hi(rho.size() - 1, 0.0);
        const pullbounds::CellSet oc = ps::outer_cells(outer_set(o, bc), rho, lo, hi).cells;
        ASSERT_TRUE(oc.shape_error().empty());
        ASSERT_GT(oc.rho.size(), rho.size());  // the cells at the zeros were split
        for (size_t c = 0; c + 1 < oc.rho.size(); ++c) {
          ASSERT_EQ(oc.status[c], ps::BoundStatus::Ok) << "cell " << c;
          const bool at_zero = std::abs(std::sin(oc.rho[c])) < 1e-9 || std::abs(std::sin(oc.rho[c + 1])) < 1e-9;
          if (at_zero) {
            EXPECT_EQ(oc.upper[2 * c], 0.0);
            EXPECT_EQ(oc.lower[2 * c], 0.0);
          }
          sine_cells += oc.kind[c] == pullbounds::CellKind::Sine;
          for (double r : random_rho(c, oc)) {
            const double up = oc.upper[2 * c] + oc.upper[2 * c + 1] * std::sin(r);
            const double low = oc.lower[2 * c] + oc.lower[2 * c + 1] * std::sin(r);
            for (const pm::SupportSet* s : {&coarse, &fine}) {
              const ps::BoundResult b = ps::FastSolver().solve(*s, r);
              ASSERT_TRUE(b.usable());
              const double slack = 1e-9 * (1.0 + std::abs(b.omega_lo) + std::abs(b.omega_hi));
              EXPECT_LE(low, b.omega_lo + slack) << bc.to_string() << " seed " << seed << " scale " << scale << " rho " << r;
              EXPECT_GE(up, b.omega_hi - slack) << bc.to_string() << " seed " << seed << " scale " << scale << " rho " << r;
              if (at_zero && std::abs(r) < 1e-3 && std::abs(b.omega_hi) > 0)
                worst_ratio = std::max(worst_ratio, std::abs(up / b.omega_hi));
              ++checked;
            }
          }
        }
      }
      // Fraction 0.5 and exact against the uniform density (CoP at the centroid).
      const std::vector<pg::Vec2> quad = pg::discretize_interior_grid(o.outline, o.h / 16);
      pg::Vec2 centroid = pg::Vec2::Zero();
      for (const auto& p : quad) centroid += p;
      centroid /= static_cast<double>(quad.size());
      const Object uo{o.outline, o.contact, centroid, o.h};
      for (const BoundClass& bc : {kHalf, kExact}) {
        std::vector<double> lo(rho.size() - 1, 0.0), hi(rho.size() - 1, 0.0);
        const pullbounds::CellSet oc = ps::outer_cells(outer_set(uo, bc), rho, lo, hi).cells;
        ASSERT_TRUE(oc.shape_error().empty());
        for (size_t c = 0; c + 1 < oc.rho.size(); ++c) {
          ASSERT_EQ(oc.status[c], ps::BoundStatus::Ok);
          // The quadrature is the cost: every cell within 0.5 of a zero, every 4th elsewhere.
          const double mid = 0.5 * (oc.rho[c] + oc.rho[c + 1]);
          if (std::abs(std::sin(mid)) > std::sin(0.5) && c % 4 != 0) continue;
          const std::vector<double> rs = random_rho(c, oc);
          for (size_t i = 0; i < rs.size(); i += 2) {  // every other one: the quadrature is the cost
            const double r = rs[i];
            const double star = uniform_rate(quad, uo.contact, uo.cop, r, 1e4 / scale, 1e-13);
            // Quadrature: the grid's measure differs from the density by O(h / 16),
            // relative to the rate; next to a zero the rate itself is ~ sin(rho).
            const double slack = 1e-3 * std::abs(star) + 1e-9 / scale;
            EXPECT_LE(oc.lower[2 * c] + oc.lower[2 * c + 1] * std::sin(r), star + slack)
                << bc.to_string() << " seed " << seed << " scale " << scale << " rho " << r;
            EXPECT_GE(oc.upper[2 * c] + oc.upper[2 * c + 1] * std::sin(r), star - slack)
                << bc.to_string() << " seed " << seed << " scale " << scale << " rho " << r;
            ++uniform_checked;
          }
        }
      }
    }
  }
  std::printf("outer cells: %ld inner solves and %ld uniform densities checked, %ld sine cells; next to rho = 0 the "
              "outer upper is at most %.4g x the inner omega_hi\n",
              checked, uniform_checked, sine_cells, worst_ratio);
  EXPECT_GT(checked, 600);
  EXPECT_GT(uniform_checked, 150);
  EXPECT_GT(sine_cells, 24);
}

// The cells partition the region: their clipped areas sum to area(R), and
// each hull lies in its square.
TEST(OuterCells, ClippedAreasSumToTheRegionAndHullsStayInTheirSquares) {
  for (uint64_t seed = 51; seed <= 58; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 50);
    const pm::OuterSet set = pm::make_outer_set(c.outline, c.grid_spacing, c.contact, c.cop, kHalf, {});
    double caps = 0.0;
    for (size_t i = 0; i < set.size(); ++i) {
      caps += set.caps[i];
      for (size_t k = set.hull_offsets[i]; k < set.hull_offsets[i + 1]; ++k) {
        const pg::Vec2 d = set.hull_points[k] - set.centres[i];
        EXPECT_LE(std::max(std::abs(d.x()), std::abs(d.y())), 0.5 * set.side * (1 + 1e-12));
      }
    }
    // sum cap_i = sum area_i / (f area) = 1 / f.
    EXPECT_NEAR(caps, 2.0, 1e-9) << "seed " << seed;
  }
}

}  // namespace
