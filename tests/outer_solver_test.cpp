// The outer bounds of the continuous object (outer/outer_solver.h): the relaxation leaf by leaf,
// the certificates, and the continuum class against discrete and density members.
#include "config/config.h"
#include "geometry/discretize.h"
#include "outer/knapsack_pricer.h"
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

pullbounds::BoundSide side_of(bool upper) { return upper ? pullbounds::BoundSide::Upper : pullbounds::BoundSide::Lower; }

using namespace pullbounds::testing::outer_fixtures;

// A random convex combination (Dirichlet(1)) of the leaf's columns.
std::vector<double> random_weights(std::mt19937_64& rng, size_t n) {
  std::exponential_distribution<double> e(1.0);
  std::vector<double> w(n);
  double s = 0;
  for (auto& x : w) s += (x = e(rng));
  for (auto& x : w) x /= s;
  return w;
}

// The core inequality of the relaxation, leaf by leaf: for a point mass at y
// (the worst case of any measure on the leaf) and rho = (1 - t) rho_a + t rho_b,
//   g(y; rho) <= sum_k w_k ((1 - t) Va_k + t Vb_k)   (upper; >= for lower),
// where y = sum_k w_k position_k. Omegas put the COR inside, at and next to
// the object, and far away.
TEST(OuterSolver, LeafMomentBoundsHoldAtRandomPointsAndRho) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long checked = 0, violations = 0;
  double worst = -1e300;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const pt::RandomCase c = pt::random_case(seed * 7919, 60);
    for (double s : {1e-3, 1.0, 1e3}) {
      const Object o = scaled(c, s);
      const pm::OuterSet set = outer_set(o, kExact);
      ps::OuterSolver solver;
      for (double width : {0.0, 0.01, 0.3}) {
        const double rho_a = u(rng) * 2 * M_PI - M_PI, rho_b = rho_a + width;
        // COR positions: random support points' frame x1 (COR on them or on
        // their line), the contact's neighbourhood, and far away.
        const pm::ContactFrame fa = pm::contact_frame(o.contact, o.cop, rho_a);
        std::vector<double> omegas{0.0, 0.1 / s, -0.1 / s, 1e-7 / s, -1e-9 / s};
        for (int k = 0; k < 5; ++k) {
          const pg::Vec2 p = fa.to_frame(set.centres[static_cast<size_t>(rng() % set.size())]);
          if (std::abs(p.x()) > 1e-9 * s) omegas.push_back(-1.0 / p.x() * (1.0 + 0.01 * (u(rng) - 0.5)));
        }
        for (double omega : omegas)
          for (bool upper : {true, false}) {
            const auto r = solver.relaxation(set, rho_a, rho_b, omega, side_of(upper));
            size_t k0 = 0;
            while (k0 < r.position.size()) {
              size_t k1 = k0;
              while (k1 < r.position.size() && r.leaf[k1] == r.leaf[k0]) ++k1;
              for (int trial = 0; trial < 2; ++trial) {
                const auto w = random_weights(rng, k1 - k0);
                const double t = trial == 0 ? (u(rng) < 0.5 ? 0.0 : 1.0) : u(rng);
                pg::Vec2 y = pg::Vec2::Zero();
                double bound = 0.0;
                for (size_t k = k0; k < k1; ++k) {
                  y += w[k - k0] * r.position[k];
                  bound += w[k - k0] * ((1 - t) * r.value_a[k] + t * r.value_b[k]);
                }
                const pg::Vec2 x = pm::contact_frame(o.contact, o.cop, (1 - t) * rho_a + t * rho_b).to_frame(y);
                const double g = pm::moment(x.x(), x.y(), omega).g;
                const double excess = (upper ? g - bound : bound - g) / s;
                ++checked;
                worst = std::max(worst, excess);
                if (excess > 1e-11) {
                  ++violations;
                  if (violations < 5)
                    ADD_FAILURE() << "seed " << seed << " scale " << s << " width " << width << " omega " << omega
                                  << (upper ? " upper" : " lower") << ": g " << g << " vs bound " << bound;
                }
              }
              k0 = k1;
            }
          }
      }
    }
  }
  std::printf("leaf bounds: %ld points checked, %ld violations, worst excess %.3g (object units)\n", checked,
              violations, worst);
  EXPECT_EQ(violations, 0);
  EXPECT_GT(checked, 100000);
}

// The pinning of capped full cells (outer_solver.cpp, refine): a mass q of a
// density <= Q / s^2 on a square of side s has its centre within
// (s/2) min(q, Q/4, Q - q) / q of the square's centre along each axis. Random
// sub-densities (random values in [0, 1] on a 40 x 40 grid, some sharpened
// towards slabs and corners, the extremes) never leave that box.
TEST(OuterSolver, CappedCellsCentreOfMassStaysInThePinnedBox) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 40;
  const double s = 1.0, Q = 1.0;  // density cap Q / s^2 = 1
  double worst = -INFINITY;
  for (int trial = 0; trial < 2000; ++trial) {
    const double power = std::pow(10.0, 2 * u(rng) - 1);  // sharpen or flatten
    const double dx = 2 * u(rng) - 1, dy = 2 * u(rng) - 1, level = u(rng);
    double mass = 0, mx = 0, my = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double x = (i + 0.5) / n - 0.5, y = (j + 0.5) / n - 0.5;
        // Every third trial: an exact slab or corner fill (the extremes).
        double phi = trial % 3 == 0 ? (dx * x + dy * y > level - 0.5 ? 1.0 : 0.0) : std::pow(u(rng), power);
        const double w = phi / (n * n);
        mass += w;
        mx += w * x;
        my += w * y;
      }
    if (mass <= 1e-9) continue;
    const double bound = 0.5 * s * std::min({mass, Q / 4, Q - mass}) / mass;
    worst = std::max(worst, std::max(std::abs(mx / mass), std::abs(my / mass)) - bound);
  }
  // The grid's own discretisation (cell centres) adds at most half a cell.
  EXPECT_LE(worst, 0.5 / n);
  std::printf("pinned box: worst excess over the bound %.3g (grid half-cell %.3g)\n", worst, 0.5 / n);
}

// The dual certificate is an upper bound of the relaxation's exact optimum
// (weak duality; checks the pricing and knapsack code) and, where the
// alternating rounds converge, equal to it.
TEST(OuterSolver, CertificateBoundsAndMeetsTheExactLpOptimum) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0, tight = 0;
  for (uint64_t seed = 11; seed <= 14; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 12);
    const Object o = scaled(c, 1.0);
    for (const BoundClass& bc : {kExact, kHalf, kPeshkin}) {
      const pm::OuterSet set = outer_set(o, bc);
      const pm::SupportSet inner = inner_set(o, bc, 1);
      ps::FastSolver fast;
      // Shallow refinement keeps the exact LP small (the check is about the
      // certificate, whatever the leaves).
      ps::OuterOptions shallow;
      shallow.max_refine_depth = 1;
      ps::OuterSolver solver(shallow);
      for (double width : {0.0, 0.05}) {
        const double rho_a = u(rng) * 2 * M_PI - M_PI;
        const ps::BoundResult b = fast.solve(inner, rho_a);
        if (!b.usable()) continue;
        for (double omega : {b.omega_lo, b.omega_hi, 0.5 * (b.omega_lo + b.omega_hi)})
          for (bool upper : {true, false}) {
            const auto cert = solver.certificate(set, rho_a, rho_a + width, omega, side_of(upper));
            const auto relax = solver.relaxation(set, rho_a, rho_a + width, omega, side_of(upper));
            double exact = upper ? -INFINITY : INFINITY;
            bool feasible = true;
            for (bool end_b : {false, true}) {
              if (end_b && width == 0.0) break;
              const auto v = ps::outer_relaxed_optimum(relax, side_of(upper), end_b);
              if (!v) feasible = false;
              else exact = upper ? std::max(exact, *v) : std::min(exact, *v);
            }
            if (!feasible) {
              EXPECT_TRUE(cert.empty || !cert.ok) << "CGAL says infeasible, the certificate does not";
              continue;
            }
            ASSERT_TRUE(cert.ok) << bc.to_string() << " seed " << seed;
            const double scale = 0.1;  // metres: moments are O(object size)
            ++cases;
            if (upper) EXPECT_GE(cert.value, exact - 1e-10 * scale) << bc.to_string() << " seed " << seed;
            else EXPECT_LE(cert.value, exact + 1e-10 * scale) << bc.to_string() << " seed " << seed;
            if (std::abs(cert.value - exact) <= 1e-9 * scale) ++tight;
            else
              std::printf("  loose: %s width %g %s: certificate %.12g exact %.12g (%zu columns)\n",
                          bc.to_string().c_str(), width, upper ? "upper" : "lower", cert.value, exact,
                          relax.position.size());
          }
      }
    }
  }
  std::printf("certificate vs exact LP: %d cases, %d within 1e-10 m\n", cases, tight);
  EXPECT_GT(cases, 40);
  EXPECT_GE(tight, cases * 9 / 10);
}

// The pricer's knapsack K(lambda) = max { sum w_k a_k : w >= 0, sum w = 1,
// sum_{k in G} w_k / cap_k <= 1 per group G }, a_k = v_k - lambda . y_k,
// against its LP dual, computed independently here: K = min over sigma of
// sigma + sum_G max(0, max_{k in G} cap_k (a_k - sigma)), a convex
// piecewise-linear function whose minimum lies at some sigma = a_k.
// Pinned squares with values affine in the site take the pricer's closed
// form (knapsack_pricer.h), the others its hull; both must give K, with
// polygons, constant (zeroth-order) squares, flat ones (t = 0) and
// squares whose two ends' frames differ mixed in, from scratch and from
// the threshold memory of an earlier price (near it and far from it).
TEST(KnapsackPricer, ClosedFormAndHullPricesMeetTheKnapsackDual) {
  namespace ps = pullbounds::solve;
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  int cases = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<ps::OuterColumn> columns;
    std::vector<double> v;  // the columns' values
    std::vector<char> affine;
    const int groups = 3 + trial % 40;
    const double total = 1.0 + 3.0 * (0.5 + 0.5 * u(rng));  // the caps sum to about 1 / f
    for (int g = 0; g < groups; ++g) {
      const double cap = total / groups;
      const int kind = (trial + g) % 4;  // 0, 1: affine pinned; 2: constant pinned; 3: polygon
      if (kind <= 2) {
        const double s = 0.02 + 0.1 * (0.5 + 0.5 * u(rng)), cx = u(rng), cy = u(rng);
        const double ta = u(rng) * M_PI, tb = ta + 0.3 * u(rng);  // frame a, frame b
        const double vc = u(rng), bx = kind == 2 || trial % 7 == 0 ? 0.0 : u(rng), by = kind == 2 ? 0.0 : u(rng);
        const double v_end = trial % 2 ? 1.0 : 0.0;  // end a or end b values
        const double h = 0.5 * s;
        const double off[9][2] = {{-h, -h}, {h, -h}, {-h, h}, {h, h}, {-h / 3, -h / 3}, {h / 3, -h / 3},
                                  {-h / 3, h / 3}, {h / 3, h / 3}, {0, 0}};
        const double caps[9] = {0.25, 0.25, 0.25, 0.25, 0.75, 0.75, 0.75, 0.75, 1.0};
        for (int k = 0; k < 9; ++k) {
          const double x = cx + std::cos(ta) * off[k][0] - std::sin(ta) * off[k][1];
          const double y = cy + std::sin(ta) * off[k][0] + std::cos(ta) * off[k][1];
          const double t = v_end ? tb : ta;  // values are affine in the frame of their end
          const double ox = std::cos(t) * off[k][0] - std::sin(t) * off[k][1];
          const double oy = std::sin(t) * off[k][0] + std::cos(t) * off[k][1];
          const double value = vc + bx * ox + by * oy;
          columns.push_back(ps::OuterColumn{x, y, caps[k] * cap, g, g});
          v.push_back(value);
        }
        affine.push_back(1);
      } else {
        for (int k = 0; k < 3 + trial % 4; ++k) {
          const double x = u(rng), y = u(rng), value = u(rng);
          u(rng);  // (the other end's value, unused here)
          columns.push_back(ps::OuterColumn{x, y, cap, g, g});
          v.push_back(value);
        }
        affine.push_back(0);
      }
    }
    // The dual at lambda, by brute force over the breakpoints.
    auto dual_at = [&](double lx, double ly, std::vector<double>& a) {
      a.resize(columns.size());
      for (size_t k = 0; k < columns.size(); ++k) a[k] = v[k] - lx * columns[k].x - ly * columns[k].y;
      double dual = INFINITY;
      for (const double sigma : a) {
        std::vector<double> pi(static_cast<size_t>(groups), 0.0);
        for (size_t k = 0; k < columns.size(); ++k)
          pi[static_cast<size_t>(columns[k].cell)] =
              std::max(pi[static_cast<size_t>(columns[k].cell)], columns[k].cap * (a[k] - sigma));
        double value = sigma;
        for (double x : pi) value += x;
        dual = std::min(dual, value);
      }
      return dual;
    };
    // A walk of multipliers: the first price starts from scratch, the next
    // ones from the threshold memory (a small step: the band holds the
    // split; a large one: it misses and the fill starts again).
    const double lx0 = trial % 5 == 0 ? 0.0 : 2.0 * u(rng), ly0 = trial % 5 == 0 ? 0.0 : 2.0 * u(rng);
    const double walk[4][2] = {{0, 0}, {1e-6, -1e-6}, {1e-3, 2e-3}, {1.5, -0.7}};
    for (const bool closed_form : {true, false}) {
      ps::KnapsackPricer pricer;
      pricer.set_columns(columns, true, closed_form ? affine : std::vector<char>{});
      pricer.set_values(v);
      ps::KnapsackPricer::Threshold memory;
      pricer.remember_threshold_in(&memory);
      for (const auto& step : walk) {
        const double lx = lx0 + step[0], ly = ly0 + step[1];
        std::vector<double> a;
        const double dual = dual_at(lx, ly, a);
        std::vector<std::pair<int, double>> fill;
        pricer.record_into(&fill);
        // With the CoP at the origin the price is K plus its allowance.
        const double price = pricer.price(columns, v, lx, ly, 0.0, 0.0);
        const double allowance = 4e-12 * (1.0 + std::abs(lx) + std::abs(ly));
        EXPECT_NEAR(price - allowance, dual, 1e-12) << "trial " << trial << (closed_form ? " closed form" : " hull");
        worst = std::max(worst, std::abs(price - allowance - dual));
        // The fill is a point of the knapsack's set that attains K.
        std::vector<double> w(columns.size(), 0.0);
        for (const auto& [k, x] : fill) w[static_cast<size_t>(k)] += x;
        double mass = 0.0, value = 0.0, cop_x = 0.0;
        std::vector<double> use(static_cast<size_t>(groups), 0.0);
        for (size_t k = 0; k < columns.size(); ++k) {
          EXPECT_GE(w[k], -1e-12);
          mass += w[k];
          value += w[k] * a[k];
          cop_x += w[k] * columns[k].x;
          use[static_cast<size_t>(columns[k].cell)] += w[k] / columns[k].cap;
        }
        for (double x : use) EXPECT_LE(x, 1.0 + 1e-12);
        EXPECT_NEAR(mass, 1.0, 1e-12);
        EXPECT_NEAR(value, dual, 1e-12);
        EXPECT_NEAR(pricer.solution_x(), cop_x, 1e-12);
        EXPECT_TRUE(std::isfinite(memory.sigma));
        ++cases;
      }
    }
  }
  std::printf("knapsack pricer against its dual: %d cases, worst |K - dual| %.2e\n", cases, worst);
}

// A solver that walks omega and rho carries its Dantzig-Wolfe fills from one
// evaluation to the next (re-valued, and spread over the new leaves where the
// refinement changed). A carried fill must stay a feasible point: the value
// its master attains can never exceed any certificate, in particular a fresh
// solver's at the same omega (weak duality), and both converge to the same
// optimum. The walk crosses the region with the COR (the leaves change), and
// the carried fills must save pricing passes.
TEST(OuterSolver, CarriedFillsStayFeasibleAndSaveWork) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0, carried_prices = 0, fresh_prices = 0;
  for (uint64_t seed = 41; seed <= 43; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 30);
    const Object o = scaled(c, 1.0);
    for (const BoundClass& bc : {kHalf, BoundClass{ClassKind::Fraction, 0.25}}) {
      const pm::OuterSet set = outer_set(o, bc);
      const pm::SupportSet inner = inner_set(o, bc, 1);
      ps::OuterSolver walker;
      double rho = u(rng) * 2 * M_PI - M_PI;
      for (int step = 0; step < 6; ++step, rho += 0.03) {
        const ps::BoundResult b = ps::FastSolver().solve(inner, rho);
        if (!b.usable()) continue;
        const double span = b.omega_hi - b.omega_lo + 1.0;
        for (int k = 0; k < 5; ++k) {
          const double omega = b.omega_lo - 0.5 * span + 2.0 * span * k / 4;
          for (bool upper : {true, false}) {
            const auto warm = walker.certificate(set, rho, rho + 0.03, omega, side_of(upper));
            ps::OuterSolver fresh_solver;
            const auto fresh = fresh_solver.certificate(set, rho, rho + 0.03, omega, side_of(upper));
            ASSERT_EQ(warm.ok, fresh.ok) << bc.to_string() << " seed " << seed << " omega " << omega;
            if (!warm.ok) continue;
            ++cases;
            carried_prices += warm.prices;
            fresh_prices += fresh.prices;
            const double slack = 1e-10;  // metres (objects of ~0.1 m)
            EXPECT_LE(warm.primal, fresh.value + slack) << bc.to_string() << " seed " << seed << " omega " << omega;
            EXPECT_LE(fresh.primal, warm.value + slack) << bc.to_string() << " seed " << seed << " omega " << omega;
            EXPECT_NEAR(warm.value, fresh.value, 1e-8) << bc.to_string() << " seed " << seed << " omega " << omega;
          }
        }
      }
    }
  }
  std::printf("carried fills: %d certificates, %d pricing passes (fresh solvers: %d)\n", cases, carried_prices,
              fresh_prices);
  EXPECT_GT(cases, 200);
  EXPECT_LT(carried_prices, fresh_prices * 7 / 10);
}

// A solver carrying its fills over pullbounds-outer's rows (every 10th rho
// from -pi) must end where a fresh solver ends: MIT ellip1, contact 5,
// fraction 0.5 at rho = 2.2 once left the lower end 0.32 rad/m loose, when a
// master over near-equal carried fills hit ThreeRowSimplex's iteration limit
// and the evaluation counted as unproven (the master now restarts without
// the pool).
TEST(OuterSolver, CarriedFillsEndWhereAFreshSolverEnds) {
  const auto cfg = pullbounds::config::load_config(std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/mit.yaml");
  auto spec = cfg;
  spec.objects.erase(std::remove_if(spec.objects.begin(), spec.objects.end(),
                                    [](const auto& o) { return o.name != "ellip1"; }),
                     spec.objects.end());
  ASSERT_EQ(spec.objects.size(), 1u);
  const auto model = pullbounds::model::build_model(spec.objects[0]);
  const BoundClass half{ClassKind::Fraction, 0.5};
  const pm::SupportSet set = model.support_set(5, half);
  const pm::OuterSet outer = pm::make_outer_set(model.spec.outline, model.spec.grid_spacing, set.contact, set.cop,
                                                half, model.spec.peshkin);
  ps::OuterOptions oo;
  oo.tolerance = 1e-6;
  ps::OuterSolver walker(oo);
  int compared = 0;
  for (int j = 0; j <= 170; j += 10) {  // 170: rho = 2.2
    const double rho = std::remainder(-M_PI + 2 * M_PI * j / 200, 2 * M_PI);
    const ps::BoundResult b = ps::FastSolver().solve(set, rho);
    if (!b.usable()) continue;
    const ps::OuterResult w = walker.solve(outer, rho, rho, b.omega_lo, b.omega_hi);
    ps::OuterSolver fresh_solver(oo);
    const ps::OuterResult f = fresh_solver.solve(outer, rho, rho, b.omega_lo, b.omega_hi);
    ASSERT_TRUE(w.usable() && f.usable()) << "rho " << rho;
    EXPECT_NEAR(w.outer_lo, f.outer_lo, 1e-4) << "rho " << rho;
    EXPECT_NEAR(w.outer_hi, f.outer_hi, 1e-4) << "rho " << rho;
    ++compared;
  }
  EXPECT_GE(compared, 15);
}

TEST(OuterSolver, FastRootsAgreeWithTheReferencePath) {
  int compared = 0;
  for (uint64_t seed = 21; seed <= 21; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 10);
    const Object o = scaled(c, 1.0);
    for (const BoundClass& bc : {kExact, kHalf}) {
      const pm::OuterSet set = outer_set(o, bc);
      const ps::BoundResult b = ps::FastSolver().solve(inner_set(o, bc, 1), c.rho);
      if (!b.usable()) continue;
      for (double width : {0.0, 0.02}) {
        ps::OuterReferenceOptions ro;
        ro.tolerance = 1e-6;
        ro.relaxation.max_refine_depth = 1;  // a small exact LP
        ps::OuterOptions fo = ro.relaxation;
        fo.tolerance = 1e-7;
        const ps::OuterResult f = ps::OuterSolver(fo).solve(set, c.rho, c.rho + width, b.omega_lo, b.omega_hi);
        const ps::OuterResult r = ps::solve_outer_reference(set, c.rho, c.rho + width, b.omega_lo, b.omega_hi, ro);
        ASSERT_TRUE(f.usable()) << f.message;
        ASSERT_TRUE(r.usable()) << r.message;
        // Both return a proven point within their tolerance of the first sign
        // change above (below) the start; the relaxation is the same.
        const double slack = 1e-5 * (1.0 + std::abs(r.outer_lo));
        EXPECT_NEAR(f.outer_hi, r.outer_hi, slack) << bc.to_string() << " seed " << seed << " width " << width;
        EXPECT_NEAR(f.outer_lo, r.outer_lo, slack) << bc.to_string() << " seed " << seed << " width " << width;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 3);
}

// Guided refinement (outer_solver.h, 4) splits only the leaves at the
// certificate's maximum; once none of them can be split, the certificate's
// active leaves are those of the full refinement, so its roots are those of
// the full refinement (or tighter, where a split made a bound worse), at a
// fraction of the leaves. Both solvers search the same way from the same
// starts; random objects, rho and widths, the uncapped classes (the fraction
// class always refines in full).
TEST(OuterSolver, GuidedRefinementIsAsTightAsTheFullOneWithFewerLeaves) {
  std::mt19937_64 rng(123);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, equal = 0;
  long guided_leaves = 0, full_leaves = 0;
  for (uint64_t seed = 61; seed <= 66; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 14);
    const Object o = scaled(c, 1.0);
    for (const BoundClass& bc : {kExact, kPeshkin}) {
      const pm::OuterSet set = outer_set(o, bc);
      const pm::SupportSet inner = inner_set(o, bc, 1);
      ps::OuterOptions guided_options, full_options;
      full_options.guided_refinement = false;
      ps::OuterSolver guided(guided_options), full(full_options);
      for (int k = 0; k < 3; ++k) {
        const double rho = u(rng) * 2 * M_PI - M_PI, width = k == 0 ? 0.0 : 0.03;
        const ps::BoundResult b = ps::FastSolver().solve(inner, rho);
        if (!b.usable()) continue;
        const ps::OuterResult g = guided.solve(set, rho, rho + width, b.omega_lo, b.omega_hi);
        const ps::OuterResult f = full.solve(set, rho, rho + width, b.omega_lo, b.omega_hi);
        ASSERT_EQ(g.status, f.status) << bc.to_string() << " seed " << seed << " rho " << rho;
        if (!g.usable()) continue;
        ++compared;
        guided_leaves += g.leaves;
        full_leaves += f.leaves;
        // Each root is within the tolerance of its relaxation's sign change.
        const double slack = 2.0 * guided_options.tolerance + 1e-9 * (1.0 + std::abs(f.outer_hi - f.outer_lo));
        EXPECT_LE(g.outer_hi, f.outer_hi + slack) << bc.to_string() << " seed " << seed << " rho " << rho;
        EXPECT_GE(g.outer_lo, f.outer_lo - slack) << bc.to_string() << " seed " << seed << " rho " << rho;
        if (std::abs(g.outer_hi - f.outer_hi) <= slack && std::abs(g.outer_lo - f.outer_lo) <= slack) ++equal;
      }
    }
  }
  std::printf("guided refinement: %d intervals, %d equal to the full refinement's, leaves %ld (full: %ld)\n", compared,
              equal, guided_leaves, full_leaves);
  EXPECT_GE(compared, 30);
  EXPECT_LT(guided_leaves, full_leaves);
}

// Sine cells with targets (OuterSineTargets): a side that beats a looser
// target ends near where the untargeted search ends; a side given a target
// beyond its root is either skipped, returning its trivial end (nu_hi = 0,
// nu_lo = -2/d), or beats it. Every end stays valid: the inner bounds of the
// support points (a subset of the continuum class for exact and Peshkin)
// lie inside nu_lo sin(rho) .. nu_hi sin(rho) at random rho of the cell.
TEST(OuterSolver, SineTargetsSkipOnlySidesThatCannotBeatThem) {
  std::mt19937_64 rng(321);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, skipped = 0, same = 0;
  for (uint64_t seed = 71; seed <= 74; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 14);
    const Object o = scaled(c, 1.0);
    for (const BoundClass& bc : {kExact, kPeshkin}) {
      const pm::OuterSet set = outer_set(o, bc);
      const pm::SupportSet inner = inner_set(o, bc, 1);
      for (double sign : {1.0, -1.0}) {
        const double a = sign > 0 ? 0.05 + 0.2 * u(rng) : -M_PI + 0.05 + 0.2 * u(rng), b = a + 0.03;
        ps::OuterSolver solver;
        const auto plain = solver.solve_sine(set, a, b);
        if (!plain.applicable || plain.status != ps::BoundStatus::Ok) continue;
        const double slack = 1e-4 * (1.0 + std::abs(plain.nu_hi) + std::abs(plain.nu_lo));
        ps::OuterSineTargets loose;
        loose.nu_hi = plain.nu_hi + 0.1 * std::abs(plain.nu_hi) + 1.0;
        loose.nu_lo = plain.nu_lo - 0.1 * std::abs(plain.nu_lo) - 1.0;
        const auto beaten = ps::OuterSolver().solve_sine(set, a, b, INFINITY, loose);
        ASSERT_EQ(beaten.status, ps::BoundStatus::Ok) << beaten.message;
        // The relaxation need not be monotone in nu: a search started
        // elsewhere may stop at another sign change near the same root.
        EXPECT_LT(beaten.nu_hi, loose.nu_hi);
        EXPECT_GT(beaten.nu_lo, loose.nu_lo);
        EXPECT_NEAR(beaten.nu_hi, plain.nu_hi, slack + 0.02 * std::abs(plain.nu_hi)) << bc.to_string() << " seed " << seed;
        EXPECT_NEAR(beaten.nu_lo, plain.nu_lo, slack + 0.02 * std::abs(plain.nu_lo)) << bc.to_string() << " seed " << seed;
        same += std::abs(beaten.nu_hi - plain.nu_hi) <= slack && std::abs(beaten.nu_lo - plain.nu_lo) <= slack;
        ps::OuterSineTargets tight;
        tight.nu_hi = plain.nu_hi - 0.2 * std::abs(plain.nu_hi) - 1.0;
        tight.nu_lo = std::min(plain.nu_lo + 0.2 * std::abs(plain.nu_lo) + 1.0, 0.5 * plain.nu_lo);
        const auto missed = ps::OuterSolver().solve_sine(set, a, b, INFINITY, tight);
        ASSERT_EQ(missed.status, ps::BoundStatus::Ok) << missed.message;
        EXPECT_TRUE(missed.nu_hi == 0.0 || missed.nu_hi < tight.nu_hi) << "nu_hi " << missed.nu_hi;
        skipped += (missed.nu_hi == 0.0) + (missed.nu_lo < plain.nu_lo - slack);
        EXPECT_LE(missed.evaluations, plain.evaluations);
        for (int k = 0; k < 8; ++k) {
          const double rho = a + (b - a) * u(rng), s = std::sin(rho);
          const ps::BoundResult in = ps::FastSolver().solve(inner, rho);
          if (!in.usable()) continue;
          const double tol = 1e-6 * (1.0 + std::abs(in.omega_hi));
          for (const auto* r : {&plain, &beaten, &missed}) {
            const double hi = s > 0 ? r->nu_hi * s : r->nu_lo * s, lo = s > 0 ? r->nu_lo * s : r->nu_hi * s;
            EXPECT_LE(in.omega_hi, hi + tol) << bc.to_string() << " seed " << seed << " rho " << rho;
            EXPECT_GE(in.omega_lo, lo - tol) << bc.to_string() << " seed " << seed << " rho " << rho;
          }
        }
        ++compared;
      }
    }
  }
  std::printf("sine targets: %d cells (%d ending where the plain search ends), %d sides skipped\n", compared, same,
              skipped);
  EXPECT_GE(compared, 8);
  EXPECT_GE(same, compared / 2);
  EXPECT_GE(skipped, compared);
}

// Every distribution on the points of a finer grid is a measure on the
// region, so (exact, Peshkin) its interval lies inside the outer one of grid h
// at the same rho, and over the rho cell. The fraction class is measured only
// (its discrete model is not a subset of the continuum class: outer_solver.h).
TEST(OuterSolver, FinerInnerIntervalsLieInsideTheOuterOne) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long checked = 0, violations = 0, fraction_checked = 0, fraction_outside = 0, fraction_empty = 0;
  double fraction_worst = 0.0;
  auto check = [&](const Object& o, const std::string& what, int rho_count) {
    for (const BoundClass& bc : {kExact, kPeshkin, kHalf}) {
      const pm::OuterSet set = outer_set(o, bc);
      ps::OuterSolver solver;
      std::vector<pm::SupportSet> fine;
      for (int refine : {1, 2, 4}) fine.push_back(inner_set(o, bc, refine));
      for (int k = 0; k < rho_count; ++k) {
        const double width = k % 2 ? 0.02 : 0.0;
        const double rho_a = u(rng) * 2 * M_PI - M_PI;
        std::vector<ps::BoundResult> in;
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& s : fine)
          for (double t : {0.0, 0.37, 1.0}) {
            if (width == 0.0 && t > 0.0) continue;
            const ps::BoundResult b = ps::FastSolver().solve(s, rho_a + t * width);
            if (!b.usable()) continue;
            in.push_back(b);
            lo = std::min(lo, b.omega_lo);
            hi = std::max(hi, b.omega_hi);
          }
        if (in.empty()) continue;
        const ps::OuterResult r = solver.solve(set, rho_a, rho_a + width, lo, hi);
        if (bc.kind == ClassKind::Fraction && r.status == ps::BoundStatus::InfeasibleClass) {
          ++fraction_empty;  // the continuum class can be empty where the discrete one is not
          continue;
        }
        ASSERT_TRUE(r.usable()) << what << " " << bc.to_string() << ": " << r.message;
        const double slack = 1e-9 * (1.0 + std::abs(lo));
        for (const auto& b : in) {
          const double out = std::max(r.outer_lo - b.omega_lo, b.omega_hi - r.outer_hi);
          if (bc.kind == ClassKind::Fraction) {
            ++fraction_checked;
            if (out > slack) {
              ++fraction_outside;
              fraction_worst = std::max(fraction_worst, out / (1.0 + std::abs(b.omega_lo)));
            }
            continue;
          }
          ++checked;
          if (out > slack) {
            ++violations;
            ADD_FAILURE() << what << " " << bc.to_string() << " rho " << rho_a << " width " << width << ": inner ["
                          << b.omega_lo << ", " << b.omega_hi << "] outer [" << r.outer_lo << ", " << r.outer_hi << "]";
          }
        }
      }
    }
  };
  for (uint64_t seed = 31; seed <= 34; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 40);
    check(scaled(c, 1.0), "random " + std::to_string(seed), 4);
  }
  const auto cfg = pullbounds::config::load_config(std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/mit.yaml");
  // make test: two objects, two contacts, the MIT grid (4 mm) made coarser
  // (8 mm) so that h / 4 stays cheap. make verify (PULLBOUNDS_OUTER_FULL=1):
  // every object and contact at the protocol's 4 mm grid.
  const bool full = std::getenv("PULLBOUNDS_OUTER_FULL") != nullptr;
  for (const auto& spec : cfg.objects) {
    if (!full && spec.name != "tri1" && spec.name != "butter") continue;
    for (size_t k = 0; k < spec.contacts.size(); ++k) {
      if (!full && k != 0 && k != 6) continue;
      check(Object{spec.outline, spec.contacts[k], spec.cops[k], (full ? 1.0 : 2.0) * spec.grid_spacing},
            spec.name + " contact " + std::to_string(k), full ? 4 : 2);
    }
  }
  std::printf("containment: %ld exact/peshkin intervals checked, %ld outside; fraction 0.5: %ld checked, %ld "
              "outside (worst %.3g relative), %ld configurations empty in the continuum\n",
              checked, violations, fraction_checked, fraction_outside, fraction_worst, fraction_empty);
  EXPECT_EQ(violations, 0);
  EXPECT_GT(checked, 100);
}

// The fraction class has no discrete inner model to check against (see
// above), so check it against members of the continuum class itself: the
// uniform density on the part of R beyond a random line holding 60% of its
// area (density 1 / (0.6 area) < 1 / (0.5 area)), whose CoP becomes the CoP
// of the problem. Its rotation rate omega* (the root of its own moment,
// monotone in omega, by bisection on a fine quadrature grid, h / 16) must lie
// in the outer interval of fraction 0.5 and of the exact class.
TEST(OuterSolver, UniformHalfPlaneDensitiesLieInsideTheOuterInterval) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  double closest = INFINITY;
  for (uint64_t seed = 61; seed <= 66; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 40);
    const std::vector<pg::Vec2> fine = pg::discretize_interior_grid(c.outline, c.grid_spacing / 16);
    for (int trial = 0; trial < 3; ++trial) {
      const double theta = u(rng) * 2 * M_PI;
      const pg::Vec2 n(std::cos(theta), std::sin(theta));
      std::vector<double> proj;
      for (const auto& p : fine) proj.push_back(n.dot(p));
      std::vector<double> sorted = proj;
      std::sort(sorted.begin(), sorted.end());
      const double cut = sorted[static_cast<size_t>(0.4 * static_cast<double>(sorted.size()))];
      std::vector<pg::Vec2> part;
      pg::Vec2 cop = pg::Vec2::Zero();
      for (size_t k = 0; k < fine.size(); ++k)
        if (proj[k] >= cut) {
          part.push_back(fine[k]);
          cop += fine[k];
        }
      cop /= static_cast<double>(part.size());
      const pg::Vec2 contact = pg::point_at_arc_length(c.outline[0], u(rng) * pg::perimeter(c.outline[0]));
      if ((cop - contact).norm() < 0.2 * c.grid_spacing) continue;
      const double rho = u(rng) * 2 * M_PI - M_PI;
      const double star = uniform_rate(part, contact, cop, rho, 1e4, 1e-12);
      const Object o{c.outline, contact, cop, c.grid_spacing};
      for (const BoundClass& bc : {kHalf, kExact}) {
        const ps::OuterResult r = ps::OuterSolver().solve(outer_set(o, bc), rho, rho, star, star);
        ASSERT_TRUE(r.usable()) << r.message;
        // Quadrature: the fine grid's measure differs from the density by O(h/16).
        const double slack = 1e-3 * (1.0 + std::abs(star));
        EXPECT_LE(r.outer_lo, star + slack) << bc.to_string() << " seed " << seed;
        EXPECT_GE(r.outer_hi, star - slack) << bc.to_string() << " seed " << seed;
        closest = std::min(closest, std::min(star - r.outer_lo, r.outer_hi - star));
        ++checked;
      }
    }
  }
  std::printf("uniform half-plane densities: %d checked, closest approach to an outer end %.3g rad/m\n", checked,
              closest);
  EXPECT_GE(checked, 24);
}

// Second order away from the COR: halving h must cut the gap between the
// outer and the inner interval at least in half (summed over rho to smooth
// out single configurations).
TEST(OuterSolver, GapShrinksAtLeastByHalfAsTheGridHalves) {
  const Object rect{{pg::Polygon{{{-0.0375, -0.025}, {0.0375, -0.025}, {0.0375, 0.025}, {-0.0375, 0.025}}}},
                    {0.0, 0.025}, {0.0, 0.0}, 0.004};
  const pt::RandomCase c = pt::random_case(41, 40);
  const Object random = {c.outline, c.contact, c.cop, 0.006};
  for (const Object* base : {&rect, &random}) {
    std::vector<double> gaps;
    for (double f : {1.0, 0.5, 0.25}) {
      Object o = *base;
      o.h *= f;
      const pm::OuterSet set = outer_set(o, kExact);
      const pm::SupportSet inner = inner_set(o, kExact, 1);
      double gap = 0.0;
      for (double rho : {0.3, 1.0, 2.5, -1.7}) {
        const ps::BoundResult b = ps::FastSolver().solve(inner, rho);
        ASSERT_TRUE(b.usable());
        const ps::OuterResult r = ps::OuterSolver().solve(set, rho, rho, b.omega_lo, b.omega_hi);
        ASSERT_TRUE(r.usable());
        gap += (b.omega_lo - r.outer_lo) + (r.outer_hi - b.omega_hi);
      }
      gaps.push_back(gap);
    }
    std::printf("outer - inner, summed over 4 rho, at h, h/2, h/4: %.4g %.4g %.4g rad/m\n", gaps[0], gaps[1], gaps[2]);
    EXPECT_LE(gaps[1], 0.5 * gaps[0]);
    EXPECT_LE(gaps[2], 0.5 * gaps[1]);
    EXPECT_GT(gaps[2], 0.0);
  }
}

TEST(OuterSolver, EmptyContinuumClassIsReported) {
  // CoP almost at a corner: no density <= 1 / (0.5 area) has it as its centre.
  const Object o{{pg::Polygon{{{0, 0}, {0.05, 0}, {0.05, 0.05}, {0, 0.05}}}}, {0.025, 0.05}, {0.002, 0.002}, 0.005};
  const pm::OuterSet set = outer_set(o, kHalf);
  const ps::OuterResult r = ps::OuterSolver().solve(set, 0.4, 0.4, 0.0, 0.0);
  EXPECT_EQ(r.status, ps::BoundStatus::InfeasibleClass) << r.message;
  // The MIT protocol's press-pull CoP at tri1's contact 2 (docs/theory.md §3: no
  // fraction-0.5 distribution): the relaxed LP is feasible there, the
  // certificates exclude every omega.
  const auto cfg = pullbounds::config::load_config(std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/mit.yaml");
  const auto* tri1 = cfg.find_object("tri1");
  ASSERT_NE(tri1, nullptr);
  const Object t{tri1->outline, tri1->contacts[2], tri1->cops[2], tri1->grid_spacing};
  for (double rho : {-2.5, -1.0, 0.7, 2.2}) {
    const ps::OuterResult e = ps::OuterSolver().solve(outer_set(t, kHalf), rho, rho, 0.0, 0.0);
    EXPECT_EQ(e.status, ps::BoundStatus::InfeasibleClass) << "rho " << rho << ": [" << e.outer_lo << ", " << e.outer_hi << "]";
  }
}

TEST(OuterSolver, RejectsBadOptionsAndIntervals) {
  ps::OuterOptions bad;
  bad.tolerance = 0.0;
  bad.max_refine_depth = 11;
  EXPECT_EQ(bad.validate().size(), 2u);
  EXPECT_THROW(ps::OuterSolver{bad}, std::invalid_argument);
  const Object o{{pg::Polygon{{{0, 0}, {0.05, 0}, {0.05, 0.05}, {0, 0.05}}}}, {0.025, 0.05}, {0.025, 0.025}, 0.005};
  const pm::OuterSet set = outer_set(o, kExact);
  ps::OuterSolver s;
  EXPECT_THROW(s.solve(set, 0.5, 0.4, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(s.solve(set, 0.0, 2.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(s.solve(set, 0.0, 0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(pm::make_outer_set(o.outline, 0.0, o.contact, o.cop, kExact, {}), std::invalid_argument);
  EXPECT_THROW(pm::make_outer_set(o.outline, 1e-6, o.contact, o.cop, kExact, {}), std::invalid_argument);
}

}  // namespace
