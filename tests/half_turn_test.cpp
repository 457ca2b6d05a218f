// The half-turn symmetry (sweep/half_turn.h, docs/theory.md §4.5): the
// mechanics first, from an independent exact LP and the reference solver
// (never from the sweep's own solves), then the grid test, the mirror of
// point values and cells, and the sweep's mirrored half checked against
// direct solves at dense random rho of (0, pi).
#include "config/config.h"
#include "model/object_model.h"
#include "outer/outer_envelope.h"
#include "solve/fast_solver.h"
#include "solve/reference_solver.h"
#include "sweep/half_turn.h"
#include "sweep/sweep.h"

#include "support/cor_oracle.h"
#include "support/cor_probe.h"
#include "support/outer_fixtures.h"
#include "support/random_cases.h"
#include "support/smoke_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "support/solver_test_names.h"

using namespace pullbounds;

namespace {

constexpr double kTol = 1e-10;
const BoundClass kClasses[] = {{ClassKind::Exact, 1.0}, {ClassKind::Fraction, 0.5}, {ClassKind::Peshkin, 1.0}};

double reach(const pm::SupportSet& set) {
  double r = 0.0;
  for (const auto& p : set.points) r = std::max(r, (p - set.contact).norm());
  return r;
}

// rho in (-pi, 0): uniform, with a third of the draws within 1e-3 of -pi or 0.
double draw_rho(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double v = u(rng);
  if (v < 1.0 / 6) return -M_PI + 1e-3 * u(rng) + 1e-12;
  if (v < 1.0 / 3) return -1e-3 * u(rng) - 1e-12;
  return -M_PI + M_PI * u(rng);
}

// The MIT square with the CoP 1% of the way from the contact (docs/theory.md
// §4.3): the COR carries mass and the feasible set has a far piece.
pm::SupportSet square_near_contact(const BoundClass& bc) { return pt::square_near_contact(0.99, bc); }

}  // namespace

// The claim at the level of the moments: max over the class at (omega, rho + pi)
// is minus the min at (-omega, rho), COR columns included, by an exact LP
// whose frame and moments are written from the definitions (support/cor_oracle.h).
TEST(HalfTurn, ExtremeMomentsAreNegatedByTheHalfTurn) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, cor_inside = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 40);
    for (const BoundClass& bc : kClasses) {
      const pm::SupportSet set = seed == 6 ? square_near_contact(bc) : pt::support_set(c, bc);
      const double R = reach(set);
      for (int k = 0; k < 4; ++k) {
        const double rho = draw_rho(rng);
        const pt::CorOracle at(set, rho), turned(set, rho + M_PI);
        for (int q = 0; q < 6; ++q) {
          // Half the omegas put the COR (-1/omega, 0) within the object's reach.
          const double omega = q % 2 ? (u(rng) < 0.5 ? -1 : 1) / (R * (0.05 + 0.95 * u(rng)))
                                     : (at.bracket_lo() + (at.bracket_hi() - at.bracket_lo()) * u(rng));
          cor_inside += q % 2;
          for (bool maximise : {true, false}) {
            const auto a = at.extreme(omega, !maximise);
            const auto b = turned.extreme(-omega, maximise);
            ASSERT_EQ(a.has_value(), b.has_value()) << "seed " << seed << " " << bc.to_string();
            if (!a) continue;
            EXPECT_NEAR(*b, -*a, 1e-9 * R) << "seed " << seed << " " << bc.to_string() << " rho " << rho
                                           << " omega " << omega << (maximise ? " max" : " min");
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(cor_inside, 100);
}

// The claim at the level of the bounds, by the reference solver (bisection
// and its own covering proof): omega_hi(rho + pi) = -omega_lo(rho).
TEST(HalfTurn, ReferenceBoundsAreMirrored) {
  std::mt19937_64 rng(7);
  ps::ReferenceOptions ref;
  ref.tolerance = 1e-9;
  int compared = 0;
  for (uint64_t seed = 11; seed <= 13; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 60);
    for (const BoundClass& bc : kClasses) {
      const pm::SupportSet set = seed == 13 ? square_near_contact(bc) : pt::support_set(c, bc);
      for (int k = 0; k < 2; ++k) {
        const double rho = draw_rho(rng);
        const ps::BoundResult a = ps::solve_reference(set, rho, ref);
        const ps::BoundResult b = ps::solve_reference(set, rho + M_PI, ref);
        ASSERT_EQ(a.status, b.status) << "seed " << seed << " " << bc.to_string() << " rho " << rho;
        if (a.status != ps::BoundStatus::Ok) continue;
        const double slack = 4 * ref.tolerance * (1.0 + std::abs(a.omega_lo) + std::abs(a.omega_hi));
        EXPECT_NEAR(b.omega_hi, -a.omega_lo, slack) << "seed " << seed << " " << bc.to_string() << " rho " << rho;
        EXPECT_NEAR(b.omega_lo, -a.omega_hi, slack) << "seed " << seed << " " << bc.to_string() << " rho " << rho;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 15);
}

TEST(HalfTurn, SplitFindsOnlyGridsSymmetricUnderTheHalfTurn) {
  const auto uniform = [](int n) {
    std::vector<double> rho;
    for (int i = 0; i < n; ++i) rho.push_back(-M_PI + 2.0 * M_PI * i / (n - 1));
    rho.back() = M_PI;
    return rho;
  };
  EXPECT_EQ(sweep::half_turn_split(uniform(201)), 100u);
  EXPECT_EQ(sweep::half_turn_split(uniform(17)), 8u);
  EXPECT_EQ(sweep::half_turn_split(uniform(3)), 1u);
  EXPECT_EQ(sweep::half_turn_split(uniform(200)), 0u);  // no node at 0
  EXPECT_EQ(sweep::half_turn_split(uniform(2)), 0u);
  EXPECT_EQ(sweep::half_turn_split({}), 0u);
  // The config's own grids (rho count, and the dense check grid).
  const config::Config& smoke = pt::smoke_fixtures::smoke();
  EXPECT_EQ(sweep::half_turn_split(smoke.rho), (smoke.rho.size() - 1) / 2);
  EXPECT_EQ(sweep::half_turn_split(sweep::dense_grid(smoke.rho, 4)), 2 * (smoke.rho.size() - 1));
  // Symmetric in count but not in place: a node moved by 1e-12, a half range.
  std::vector<double> moved = uniform(17);
  moved[11] += 1e-12;
  EXPECT_EQ(sweep::half_turn_split(moved), 0u);
  std::vector<double> half{-M_PI / 2, -M_PI / 4, 0.0, M_PI / 4, M_PI / 2};
  EXPECT_EQ(sweep::half_turn_split(half), 0u);
  // Uneven but symmetric spacing is fine: only rho[j + m] = rho[j] + pi matters.
  std::vector<double> uneven{-M_PI, -2.0, 0.0, M_PI - 2.0, M_PI};
  EXPECT_EQ(sweep::half_turn_split(uneven), 2u);
}

TEST(HalfTurn, MirrorCellsMapsEveryCoefficientKindAndStatus) {
  const std::vector<double> grid{-M_PI, -M_PI / 2, 0.0, M_PI / 2, M_PI};
  CellSet first;
  first.rho = {-M_PI, -2.5, -M_PI / 2, 0.0};
  first.upper = {0.0, -3.0, 1.5, 0.25, 2.0, 0.0};
  first.lower = {0.0, -5.0, -1.0, 0.5, -4.0, 0.0};
  first.kind = {CellKind::Sine, CellKind::Affine, CellKind::Constant};
  first.status = {BoundStatus::Ok, BoundStatus::Failed, BoundStatus::Ok};
  const CellSet all = sweep::mirror_cells(first, grid, 2);
  ASSERT_TRUE(all.shape_error().empty()) << all.shape_error();
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all.rho[3], 0.0);
  EXPECT_EQ(all.rho[4], -2.5 + M_PI);
  EXPECT_EQ(all.rho[5], grid[3]);  // a node's image is the grid's node
  EXPECT_EQ(all.rho[6], grid[4]);
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(all.upper[2 * (c + 3)], -first.lower[2 * c]) << c;
    EXPECT_EQ(all.upper[2 * (c + 3) + 1], first.lower[2 * c + 1]) << c;
    EXPECT_EQ(all.lower[2 * (c + 3)], -first.upper[2 * c]) << c;
    EXPECT_EQ(all.lower[2 * (c + 3) + 1], first.upper[2 * c + 1]) << c;
    EXPECT_EQ(all.kind[c + 3], first.kind[c]);
    EXPECT_EQ(all.status[c + 3], first.status[c]);
  }
  EXPECT_FALSE(std::signbit(all.upper[6]));  // a sine cell's zero constant stays +0
  // The mirrored claim is the claim at rho - pi negated: at every rho' of a
  // mirrored cell, upper(rho') = -lower(rho' - pi) and lower(rho') = -upper(rho' - pi).
  for (size_t c = 0; c < 3; ++c)
    for (double t : {0.0, 0.3, 1.0}) {
      const double r = first.rho[c] + t * (first.rho[c + 1] - first.rho[c]);
      EXPECT_NEAR(all.line_at(BoundSide::Upper, c + 3, std::sin(r + M_PI)),
                  -first.line_at(BoundSide::Lower, c, std::sin(r)), 1e-15 * 8);
      EXPECT_NEAR(all.line_at(BoundSide::Lower, c + 3, std::sin(r + M_PI)),
                  -first.line_at(BoundSide::Upper, c, std::sin(r)), 1e-15 * 8);
    }
  // What it cannot mirror.
  CellSet short_of_zero = first;
  short_of_zero.rho.back() = -0.1;
  EXPECT_THROW(sweep::mirror_cells(short_of_zero, grid, 2), std::invalid_argument);
  EXPECT_THROW(sweep::mirror_cells(first, {-M_PI, -1.0, 0.0, 1.0, M_PI}, 2), std::invalid_argument);
  EXPECT_THROW(sweep::mirror_cells(first, grid, 1), std::invalid_argument);
  CellSet bad_shape = first;
  bad_shape.kind.pop_back();
  EXPECT_THROW(sweep::mirror_cells(bad_shape, grid, 2), std::invalid_argument);
  std::vector<double> lo(5), hi(5);
  std::vector<BoundStatus> st(4);
  EXPECT_THROW(sweep::mirror_point_values(2, lo, hi, st), std::invalid_argument);
}

// The sweep's mirrored half against direct solves: on the smoke config, every
// certified cell of (0, pi) holds at its ends and at random rho (a quarter of
// them within 1e-6 of an end), and the mirrored point values agree with
// direct solves to the solver's tolerance; the first half is the same as a
// sweep that solves every rho, bit for bit at the point values.
TEST(HalfTurn, SweepsMirroredHalfHoldsAgainstDirectSolves) {
  const config::Config& cfg = pt::smoke_fixtures::smoke();
  ASSERT_TRUE(cfg.solver.half_turn);
  const sweep::SweepResult& mirrored = pt::smoke_fixtures::full_sweep();
  config::Config every = cfg;
  every.solver.half_turn = false;
  const sweep::SweepResult direct = sweep::run_sweep(every, pt::smoke_fixtures::models(), sweep::Shard{}, 2, {}, false);
  const size_t m = sweep::half_turn_split(mirrored.rho_dense);
  ASSERT_GT(m, 0u);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long cells = 0, probes = 0, oracle_checks = 0;
  pt::Verdict verdict;
  const auto tasks = sweep::enumerate_tasks(cfg);
  for (size_t t = 0; t < tasks.size(); ++t) {
    const sweep::TaskResult& r = mirrored.tasks[t];
    const sweep::TaskResult& d = direct.tasks[t];
    EXPECT_EQ(d.mirrored_rho, 0);
    for (size_t j = 0; j <= m; ++j) {
      EXPECT_EQ(r.omega_lo[j], d.omega_lo[j]) << t << " " << j;
      EXPECT_EQ(r.omega_hi[j], d.omega_hi[j]) << t << " " << j;
    }
    for (size_t j = m + 1; j < r.status.size(); ++j) {
      ASSERT_EQ(r.status[j], d.status[j]) << t << " " << j;
      EXPECT_EQ(r.omega_hi[j], -r.omega_lo[j - m]) << t << " " << j;  // mirrored, not solved
      EXPECT_EQ(r.omega_lo[j], -r.omega_hi[j - m]) << t << " " << j;
      const double s = 4 * kTol * (1.0 + std::abs(d.omega_lo[j]) + std::abs(d.omega_hi[j]));
      EXPECT_NEAR(r.omega_lo[j], d.omega_lo[j], s) << t << " " << j;
      EXPECT_NEAR(r.omega_hi[j], d.omega_hi[j], s) << t << " " << j;
    }
    const auto set = pt::smoke_fixtures::models()[tasks[t].object].support_set(tasks[t].contact,
                                                                               cfg.classes[tasks[t].bound_class]);
    ps::FastSolver fast(ps::FastOptions{kTol});
    const CellSet& cs = r.cells;
    for (size_t c = 0; c < cs.size(); ++c) {
      if (cs.rho[c] < 0.0 || !cs.certified(c)) continue;
      ++cells;
      const double a = cs.rho[c], b = cs.rho[c + 1];
      std::vector<double> at{a, b};
      for (int k = 0; k < 3; ++k) at.push_back(a + (b - a) * u(rng));
      at.push_back(std::min(b, a + 1e-6 * u(rng)));
      at.push_back(std::max(a, b - 1e-6 * u(rng)));
      for (double x : at) {
        const ps::BoundResult p = fast.solve(set, x);
        ASSERT_EQ(p.status, ps::BoundStatus::Ok) << t << " rho " << x;
        const double up = cs.line_at(BoundSide::Upper, c, std::sin(x)), lo = cs.line_at(BoundSide::Lower, c, std::sin(x));
        const double excess = std::max(p.omega_hi - up, lo - p.omega_lo);
        ++probes;
        if (excess <= 4 * kTol * (1.0 + std::abs(up) + std::abs(lo))) continue;
        // A point solve beyond the cell is either a broken cell or a point
        // solve that is loose there (its ends are outer sides, and near
        // degenerate frames its covering proof can stop short of the
        // truth). The exact oracle decides: beyond the cell, at the point
        // solve's own ends and where the COR crosses a point near the axis.
        ++oracle_checks;
        std::vector<double> extra{p.omega_lo, p.omega_hi};
        const auto frame = pm::contact_frame(set.contact, set.cop, x);
        for (const auto& q : set.points) {
          const auto f = frame.to_frame(q);
          if (std::abs(f.y()) > 1e-6 || std::abs(f.x()) < 1e-9) continue;
          for (double k : {-1e-6, -1e-9, 0.0, 1e-9, 1e-6}) extra.push_back(-1.0 / f.x() * (1.0 + k));
        }
        pt::probe(set, x, lo, up, rng, 20, verdict,
                  "task " + std::to_string(t) + " cell " + std::to_string(c) + " at rho " + std::to_string(x), 200,
                  extra);
        ASSERT_EQ(verdict.unsafe, 0) << verdict.first;
      }
    }
  }
  RecordProperty("oracle_checks", std::to_string(oracle_checks));
  EXPECT_GT(cells, 2000);
  EXPECT_GT(probes, 14000);
}

// The outer cells of the continuous object (docs/theory.md §10), as the sweep
// mirrors them for fit.dominate = outer: cells of [-pi, 0] mirrored onto
// (0, pi) must contain the discrete solves of grids h and h/2 (measures of
// the region) solved directly at random rho of (0, pi), some within 1e-6 of
// a cell end.
TEST(HalfTurn, MirroredOuterCellsContainDirectInnerSolves) {
  namespace of = pt::outer_fixtures;
  std::vector<double> rho;
  for (int j = 0; j <= 12; ++j) rho.push_back(-M_PI + 2 * M_PI * j / 12);
  rho[6] = 0.0;
  rho.back() = M_PI;
  const size_t m = sweep::half_turn_split(rho);
  ASSERT_EQ(m, 6u);
  const std::vector<double> first(rho.begin(), rho.begin() + 7);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long checked = 0;
  for (const auto& [seed, scale] : {std::pair{91u, 1.0}, std::pair{92u, 1e-3}}) {
    const of::Object o = of::scaled(pt::random_case(seed, 40), scale);
    for (const BoundClass& bc : {of::kExact, of::kPeshkin}) {
      std::vector<double> lo(m, 0.0), hi(m, 0.0);
      const CellSet half = ps::outer_cells(of::outer_set(o, bc), first, lo, hi).cells;
      const CellSet all = sweep::mirror_cells(half, rho, m);
      ASSERT_TRUE(all.shape_error().empty()) << all.shape_error();
      const pm::SupportSet coarse = of::inner_set(o, bc, 1), fine = of::inner_set(o, bc, 2);
      for (size_t c = half.size(); c < all.size(); ++c) {
        ASSERT_TRUE(all.certified(c));
        const double a = all.rho[c], b = all.rho[c + 1];
        for (double r : {a + u(rng) * (b - a), a + u(rng) * (b - a), a + 1e-6 * u(rng), b - 1e-6 * u(rng)}) {
          for (const pm::SupportSet* s : {&coarse, &fine}) {
            const ps::BoundResult p = ps::FastSolver().solve(*s, r);
            ASSERT_TRUE(p.usable());
            const double slack = 1e-9 * (1.0 + std::abs(p.omega_lo) + std::abs(p.omega_hi));
            EXPECT_LE(all.line_at(BoundSide::Lower, c, std::sin(r)), p.omega_lo + slack)
                << bc.to_string() << " seed " << seed << " rho " << r;
            EXPECT_GE(all.line_at(BoundSide::Upper, c, std::sin(r)), p.omega_hi - slack)
                << bc.to_string() << " seed " << seed << " rho " << r;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 150);
}
