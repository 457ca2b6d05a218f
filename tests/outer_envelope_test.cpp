// The outer envelope over a rho grid (outer/outer_envelope.h).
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

// The envelope over a whole rho grid (what tables store): point solves at
// dense random rho, and of the finer grid, stay inside their cell's interval.
TEST(OuterEnvelope, DenseInnerSolvesStayInsideTheirCells) {
  const pt::RandomCase c = pt::random_case(71, 40);
  const Object o = scaled(c, 1.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long checked = 0;
  for (const BoundClass& bc : {kExact, kPeshkin}) {
    const pm::SupportSet coarse = inner_set(o, bc, 1), fine = inner_set(o, bc, 2);
    std::vector<double> rho, lo, hi;
    std::vector<ps::BoundStatus> st;
    for (int j = 0; j <= 40; ++j) {
      rho.push_back(-M_PI + 2 * M_PI * j / 40);
      const ps::BoundResult b = ps::FastSolver().solve(coarse, rho.back());
      lo.push_back(b.omega_lo);
      hi.push_back(b.omega_hi);
      st.push_back(b.status);
    }
    const ps::OuterEnvelope e = ps::outer_envelope(outer_set(o, bc), rho, lo, hi, st);
    for (size_t k = 0; k + 1 < rho.size(); ++k) {
      ASSERT_EQ(e.status[k], ps::BoundStatus::Ok) << e.message;
      for (int trial = 0; trial < 4; ++trial) {
        const double r = rho[k] + u(rng) * (rho[k + 1] - rho[k]);
        for (const pm::SupportSet* s : {&coarse, &fine}) {
          const ps::BoundResult b = ps::FastSolver().solve(*s, r);
          ASSERT_TRUE(b.usable());
          EXPECT_LE(e.lower[k], b.omega_lo + 1e-9 * (1 + std::abs(b.omega_lo))) << bc.to_string() << " rho " << r;
          EXPECT_GE(e.upper[k], b.omega_hi - 1e-9 * (1 + std::abs(b.omega_hi))) << bc.to_string() << " rho " << r;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 40 * 4 * 2);
  EXPECT_THROW(ps::outer_envelope(outer_set(o, kExact), {0.0, 2.0}, {0, 0}, {0, 0}, {ps::BoundStatus::Ok, ps::BoundStatus::Ok}),
               std::invalid_argument);
}

}  // namespace
