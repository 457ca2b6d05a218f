// Certified cells (docs/theory.md §9): every point solve inside a cell lies within the
// cell's interval, wherever we try hardest to break it (dense random rho,
// rho next to 0 and pi, around COR events, tiny and huge objects), and the
// second-order excess falls ~4x per halving of the cell width.
#include "config/config.h"
#include "geometry/discretize.h"
#include "model/object_model.h"
#include "cells/cell_solver.h"
#include "cells/level_lifts.h"
#include "solve/fast_solver.h"
#include "support/random_cases.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "support/solver_test_names.h"

namespace {
constexpr double kTol = 1e-10;
// A point solve returns the outer side of a 1e-10 bracket and so does a cell:
// the two may differ by the sum of the tolerances, relative to the object scale.
double slack(double omega_scale) { return 4 * kTol * (1.0 + omega_scale); }

std::vector<double> uniform_grid(int nodes) {
  std::vector<double> rho;
  for (int i = 0; i < nodes; ++i) rho.push_back(-M_PI + 2.0 * M_PI * i / (nodes - 1));
  rho.back() = M_PI;
  return rho;
}

pm::SupportSet scaled_set(const pt::RandomCase& c, const BoundClass& bc, double scale) {
  return pt::scaled(pt::support_set(c, bc), scale);
}

struct Tally {
  long checked = 0, violations = 0;
  double worst = -1e300;
};

// Checks point solves at `per_cell` random rho in every cell, plus the cell
// ends and points within 1e-9 of them (the steepest spots of a step sit there).
void check_cells(const pm::SupportSet& set, const ps::CellCertificate& cert, std::mt19937_64& rng, int per_cell,
                 Tally& tally, const std::string& what) {
  const std::vector<double>& rho = cert.rho;  // the cell grid, refinement included
  ASSERT_EQ(rho.size(), cert.cells.size() + 1);
  ps::FastSolver fast(ps::FastOptions{kTol});
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t c = 0; c < cert.cells.size(); ++c) {
    const ps::CellResult& cell = cert.cells[c];
    ASSERT_NE(cell.status, ps::BoundStatus::Failed) << what << " cell " << c;
    if (cell.status != ps::BoundStatus::Ok) continue;
    std::vector<double> probes{rho[c], rho[c + 1], rho[c] + 1e-9, rho[c + 1] - 1e-9};
    for (int k = 0; k < per_cell; ++k) probes.push_back(rho[c] + u(rng) * (rho[c + 1] - rho[c]));
    for (double r : probes) {
      r = std::clamp(r, rho[c], rho[c + 1]);
      const ps::BoundResult b = fast.solve(set, r);
      ASSERT_EQ(b.status, ps::BoundStatus::Ok) << what << " rho " << r;
      const double up = cell.upper.at(r), lo = cell.lower.at(r);
      const double s = slack(std::max(std::abs(up), std::abs(lo)));
      const double excess = std::max(b.omega_hi - up, lo - b.omega_lo);
      ++tally.checked;
      tally.worst = std::max(tally.worst, excess);
      if (excess > s) {
        ++tally.violations;
        ADD_FAILURE() << what << ": cell " << c << " [" << rho[c] << ", " << rho[c + 1] << "] kind "
                      << static_cast<int>(cell.kind) << " at rho " << r << ": point [" << b.omega_lo << ", "
                      << b.omega_hi << "] vs cell [" << lo << ", " << up << "]";
        if (tally.violations > 5) return;
      }
    }
  }
}
}  // namespace

TEST(CellSolver, PointSolvesLieInsideTheirCellsOverRandomPolygons) {
  std::mt19937_64 rng(20261214);
  Tally tally;
  const std::vector<double> grid = uniform_grid(97);
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 90);
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Fraction, 0.5},
                                 BoundClass{ClassKind::Peshkin, 1.0}}) {
      // Tiny, unit and huge objects in turn: the certificate must be scale-free.
      for (double scale : {std::array<double, 3>{1e-3, 1.0, 1e3}[(seed + static_cast<int>(bc.kind)) % 3]}) {
        const pm::SupportSet set = scaled_set(c, bc, scale);
        const ps::CellCertificate cert = ps::certify_cells(set, grid);
        check_cells(set, cert, rng, 3, tally,
                    "seed " + std::to_string(seed) + " " + bc.to_string() + " scale " + std::to_string(scale));
        if (tally.violations > 5) return;
      }
    }
  }
  EXPECT_EQ(tally.violations, 0);
  EXPECT_GT(tally.checked, 8000);
}

// Median over random interior rho of cert - point value (upper) and point
// value - cert (lower), over the cells where `use` holds.
struct Gap {
  double upper = 0, lower = 0;
};
template <class Use>
Gap median_gap(const pm::SupportSet& set, const ps::CellCertificate& cert, uint64_t seed, Use use) {
  ps::FastSolver fast(ps::FastOptions{kTol});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> up, lo;
  for (size_t c = 0; c < cert.cells.size(); ++c) {
    const auto& cell = cert.cells[c];
    for (int k = 0; k < 4; ++k) {
      const double r = cert.rho[c] + u(rng) * (cert.rho[c + 1] - cert.rho[c]);  // same draws for every cert
      if (cell.status != ps::BoundStatus::Ok || !use(c)) continue;
      const auto b = fast.solve(set, r);
      up.push_back(cell.upper.at(r) - b.omega_hi);
      lo.push_back(b.omega_lo - cell.lower.at(r));
    }
  }
  Gap g;
  if (up.empty()) return g;
  std::nth_element(up.begin(), up.begin() + up.size() / 2, up.end());
  std::nth_element(lo.begin(), lo.begin() + lo.size() / 2, lo.end());
  g.upper = up[up.size() / 2];
  g.lower = lo[lo.size() / 2];
  return g;
}

TEST(CellSolver, AffineCellsHoldAndRemoveMostOfTheStaircase) {
  // The affine form is a tightening of the constant one (same proof, plus the
  // levels): every probe inside, most constant cells become affine, and on
  // those cells the median gap over the true curve drops well below the
  // constant staircase's (about |slope| delta / 2 on a sloped stretch; what is
  // left is the end problems' own O(delta^2) lift and one level step).
  // Measured: 0.1 to 0.5 of the constant's.
  // A table's cell width (2 pi / 800) on a stretch away from the equilibria,
  // where the staircase, not the O(delta^2) lift, is what a constant cell
  // adds; plus a coarse whole-turn grid for containment.
  std::mt19937_64 rng(77);
  std::vector<double> grid;
  for (int i = 0; i <= 160; ++i) grid.push_back(0.3 + i * (2.0 * M_PI / 800.0));
  for (uint64_t seed : {4u, 11u}) {
    const pt::RandomCase c = pt::random_case(seed, 110);
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Fraction, 0.5}}) {
      const pm::SupportSet set = pt::support_set(c, bc);
      const std::string what = "seed " + std::to_string(seed) + " " + bc.to_string();
      // Refinement off in both: it judges the final (affine) form, so with
      // it the two would split different cells.
      ps::CellOptions constant;
      constant.affine_levels = 0;
      constant.max_refine_depth = constant.max_gross_depth = 0;
      const ps::CellCertificate flat = ps::certify_cells(set, grid, constant);
      ps::CellOptions fine;  // all levels wherever the constant's spread allows any
      fine.affine_step = 1e-6;
      fine.affine_relative = 0.0;
      fine.max_refine_depth = fine.max_gross_depth = 0;
      const ps::CellCertificate sloped = ps::certify_cells(set, grid, fine);
      ASSERT_EQ(flat.rho, sloped.rho) << what;
      Tally tally;
      check_cells(set, sloped, rng, 4, tally, what);
      EXPECT_EQ(tally.violations, 0) << what;
      long affine = 0, constant_cells = 0;
      ps::FastSolver fast(ps::FastOptions{kTol});
      for (size_t k = 0; k < sloped.cells.size(); ++k) {
        if (flat.cells[k].kind != ps::CellKind::Constant || flat.cells[k].status != ps::BoundStatus::Ok) continue;
        ++constant_cells;
        affine += sloped.cells[k].kind == ps::CellKind::Affine;
        // Above the constant it replaces by at most half the constant's own
        // spread over the end values (one step of at least two), at either end.
        const auto a = fast.solve(set, sloped.rho[k]), b = fast.solve(set, sloped.rho[k + 1]);
        const double up = flat.cells[k].upper.constant, lo = flat.cells[k].lower.constant;
        const double up_step = 0.5 * (up - std::min(a.omega_hi, b.omega_hi));
        const double lo_step = 0.5 * (std::max(a.omega_lo, b.omega_lo) - lo);
        for (double r : {sloped.rho[k], sloped.rho[k + 1]}) {
          EXPECT_LE(sloped.cells[k].upper.at(r), up + up_step + 1e-9) << what << " cell " << k;
          EXPECT_GE(sloped.cells[k].lower.at(r), lo - lo_step - 1e-9) << what << " cell " << k;
        }
      }
      EXPECT_GT(affine, constant_cells / 2) << what;
      auto became_affine = [&](size_t k) { return sloped.cells[k].kind == ps::CellKind::Affine; };
      const Gap gf = median_gap(set, flat, 5, became_affine), gs = median_gap(set, sloped, 5, became_affine);
      std::printf("%s: median gap on %ld affine cells: upper %.3g -> %.3g, lower %.3g -> %.3g rad/m\n", what.c_str(),
                  affine, gf.upper, gs.upper, gf.lower, gs.lower);
      EXPECT_LT(gs.upper, 0.6 * gf.upper) << what;
      EXPECT_LT(gs.lower, 0.6 * gf.lower) << what;
    }
  }
}

// Affine levels that share one lift pass (CellOptions::levels_per_lift): the
// lifts of a group of levels hold on the union of their omega intervals, so
// every level is still proven on its own interval. Every probe stays inside
// for groups of 4 and for one group per side (64), over random polygons of
// every class at three scales, with all levels in use; the grouping must
// change some certificates (else this tests nothing), and bad counts are refused.
TEST(CellSolver, LevelsSharingALiftPassStillHold) {
  std::mt19937_64 rng(4242);
  const std::vector<double> grid = uniform_grid(65);
  long changed = 0;
  Tally tally;
  for (uint64_t seed : {3u, 9u, 21u}) {
    const pt::RandomCase c = pt::random_case(seed, 80);
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Fraction, 0.5},
                                 BoundClass{ClassKind::Peshkin, 1.0}}) {
      const double scale = std::array<double, 3>{1e-3, 1.0, 1e3}[(seed + static_cast<int>(bc.kind)) % 3];
      const pm::SupportSet set = scaled_set(c, bc, scale);
      ps::CellOptions own;  // every level its own lifts; refinement off so that the grids agree
      own.levels_per_lift = 1;
      own.affine_step = 1e-6;
      own.affine_relative = 0.0;
      own.max_refine_depth = own.max_gross_depth = 0;
      const ps::CellCertificate base = ps::certify_cells(set, grid, own);
      for (int group : {4, 64}) {
        ps::CellOptions shared = own;
        shared.levels_per_lift = group;
        const ps::CellCertificate cert = ps::certify_cells(set, grid, shared);
        const std::string what = "seed " + std::to_string(seed) + " " + bc.to_string() + " group " +
                                 std::to_string(group);
        ASSERT_EQ(cert.rho, base.rho) << what;
        for (size_t k = 0; k < cert.cells.size(); ++k)
          changed += cert.cells[k].upper.constant != base.cells[k].upper.constant ||
                     cert.cells[k].lower.constant != base.cells[k].lower.constant;
        check_cells(set, cert, rng, 4, tally, what);
        if (tally.violations > 5) return;
      }
    }
  }
  // Where the lifts depend most on their omega range: the COR inside the
  // object and passing support points (the MIT square, CoP at 90% and 99% of
  // the way to a contact near its edge: omega up to ~400 rad/m).
  for (double weight : {0.9, 0.99}) {
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Peshkin, 1.0}}) {
      const pm::SupportSet set = pt::square_near_contact(weight, bc, 0.006, pm::PeshkinDisc{24, 0.012});
      ps::CellOptions shared;
      shared.levels_per_lift = 64;
      shared.affine_step = 1e-6;
      shared.affine_relative = 0.0;
      const ps::CellCertificate cert = ps::certify_cells(set, grid, shared);
      check_cells(set, cert, rng, 4, tally, "square, CoP weight " + std::to_string(weight) + " " + bc.to_string());
      if (tally.violations > 5) return;
    }
  }
  EXPECT_EQ(tally.violations, 0);
  EXPECT_GT(tally.checked, 6000);
  EXPECT_GT(changed, 20);
  const pt::RandomCase c = pt::random_case(3, 40);
  const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Exact, 1.0});
  for (int bad : {0, 65}) {
    ps::CellOptions o;
    o.levels_per_lift = bad;
    EXPECT_THROW(ps::certify_cells(set, grid, o), std::invalid_argument) << bad;
  }
}

// The grouping itself (cells/level_lifts.h), as the affine levels use it top
// down: every level's interval lies in the lifts' range it is evaluated with,
// that range is the union of the group's intervals (no wider), and a group of
// g levels takes one lift pass: ceil(n / g) passes for n levels.
TEST(CellSolver, LevelGroupsCoverEveryLevelWithOnePassPerGroup) {
  namespace cd = ps::cells_detail;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t n = 1 + static_cast<size_t>(u(rng) * 40);
    std::vector<double> level;
    double y = -50.0 + 100.0 * u(rng);
    for (size_t k = 0; k < n; ++k) level.push_back(y += 1e-4 + u(rng));
    const double ymax = y + 1e-4 + u(rng);
    const double sigma = trial % 2 ? 1.0 : -1.0;
    for (int group : {1, 2, 3, 7, 64}) {
      cd::LiftRange lifts;
      int passes = 0;
      for (size_t k = n; k-- > 0;) {
        const double y1 = k + 1 < n ? level[k + 1] : ymax;
        const double from = std::min(sigma * level[k], sigma * y1), to = std::max(sigma * level[k], sigma * y1);
        if (!lifts.covers(from, to)) {
          lifts = cd::group_lift_range(level, ymax, k, group, sigma);
          ++passes;
          const size_t low = k + 1 >= static_cast<size_t>(group) ? k + 1 - static_cast<size_t>(group) : 0;
          EXPECT_EQ(lifts.lo, std::min(sigma * level[low], sigma * y1)) << trial << " " << group << " " << k;
          EXPECT_EQ(lifts.hi, std::max(sigma * level[low], sigma * y1)) << trial << " " << group << " " << k;
        }
        ASSERT_TRUE(lifts.covers(from, to)) << trial << " " << group << " " << k;
      }
      EXPECT_EQ(passes, static_cast<int>((n + static_cast<size_t>(group) - 1) / static_cast<size_t>(group)))
          << trial << " " << group;
    }
  }
}

TEST(CellSolver, SpikeLevelsHoldAndCutTheSpikes) {
  // Spike cells: where the COR passes a support point at some omega between
  // the curve and the node roots, the node lifts are only |g| <= r and the
  // cell sits far beyond the curve. The spike levels (narrow omega intervals,
  // chained) must keep every probe inside; they only add levels below the
  // others (whose proofs are unchanged), so the summed excess cannot grow;
  // over a whole turn at a table's cell width they remove part of it
  // (measured on the MIT butter sweep: cells > 1 rad/m beyond the samples
  // 4948 -> 3700, p95 excess 0.20 -> 0.10 rad/m).
  std::mt19937_64 rng(91);
  const std::vector<double> grid = uniform_grid(401);
  for (uint64_t seed : {4u, 23u}) {
    const pt::RandomCase c = pt::random_case(seed, 110);
    const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Exact, 1.0});
    const std::string what = "seed " + std::to_string(seed);
    // Refinement off in both (it judges the final form, which the spike
    // levels change), so that the same cells are compared.
    ps::CellOptions off, on;
    off.spike_levels = 0;
    off.max_refine_depth = off.max_gross_depth = 0;
    on.max_refine_depth = on.max_gross_depth = 0;
    const ps::CellCertificate before = ps::certify_cells(set, grid, off);
    const ps::CellCertificate after = ps::certify_cells(set, grid, on);
    ASSERT_EQ(before.rho, after.rho) << what;
    Tally tally;
    check_cells(set, after, rng, 2, tally, what);
    EXPECT_EQ(tally.violations, 0) << what;
    ps::FastSolver fast(ps::FastOptions{kTol});
    double excess_before = 0.0, excess_after = 0.0;
    for (size_t k = 0; k < after.cells.size(); ++k) {
      const ps::CellResult &b = before.cells[k], &a = after.cells[k];
      if (a.status != ps::BoundStatus::Ok || b.status != ps::BoundStatus::Ok) continue;
      const auto p = fast.solve(set, after.rho[k]), q = fast.solve(set, after.rho[k + 1]);
      const double hi = std::max(p.omega_hi, q.omega_hi), lo = std::min(p.omega_lo, q.omega_lo);
      for (double r : {after.rho[k], after.rho[k + 1]}) {
        excess_before += std::max(0.0, b.upper.at(r) - hi) + std::max(0.0, lo - b.lower.at(r));
        excess_after += std::max(0.0, a.upper.at(r) - hi) + std::max(0.0, lo - a.lower.at(r));
      }
    }
    std::printf("%s: summed excess over the end point values %.4g -> %.4g rad/m\n", what.c_str(), excess_before,
                excess_after);
    EXPECT_LE(excess_after, excess_before) << what;
  }
}

TEST(CellSolver, AbandoningSplitCellsKeepsEverySplitDecision) {
  // Refinement judges a loose cell by its final (affine) form and stops
  // those levels early where they already put the form beyond the excess of
  // the most halvings this pass may make (CellOptions::abandon_split_cells).
  // That must only save work: with verify_abandoned every abandoned cell is
  // also finished on the same inputs, and the split decision must be the
  // same. On the MIT hex, contact 9, exact class, at the table's cell grid
  // (where judging the constant form by the levels alone, forgetting that a
  // cell no line improves is judged against the larger point value, gave
  // two other decisions), and on random polygons of every class, whose
  // refined grids must also equal those of a run that finishes every cell.
  // The early stops must happen, or this compares nothing.
  long abandoned = 0, mismatches = 0;
  ps::CellOptions verify;
  verify.verify_abandoned = true;
  {
    static const pullbounds::config::Config cfg =
        pullbounds::config::load_config(std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/mit.yaml");
    const auto* spec = cfg.find_object("hex");
    ASSERT_NE(spec, nullptr);
    const auto model = pullbounds::model::build_model(*spec);
    const pm::SupportSet set = model.support_set(9, BoundClass{ClassKind::Exact, 1.0});
    const std::vector<double> grid = ps::refine_for_sine_cells(set, uniform_grid(801));
    const ps::CellCertificate cert = ps::certify_cells(set, grid, verify);
    std::printf("MIT hex contact 9 exact: %zu cells, %ld judged cells abandoned, %ld decided otherwise\n",
                cert.cells.size(), cert.abandoned, cert.abandon_mismatches);
    abandoned += cert.abandoned;
    mismatches += cert.abandon_mismatches;
  }
  std::mt19937_64 rng(57);
  const std::vector<double> grid = uniform_grid(201);
  for (uint64_t seed : {23u, 31u}) {
    const pt::RandomCase c = pt::random_case(seed, 110);
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Fraction, 0.5},
                                 BoundClass{ClassKind::Peshkin, 1.0}}) {
      const pm::SupportSet set = pt::support_set(c, bc);
      const std::string what = "seed " + std::to_string(seed) + " class " + std::to_string(static_cast<int>(bc.kind));
      ps::CellOptions finish;
      finish.abandon_split_cells = false;
      const ps::CellCertificate full = ps::certify_cells(set, grid, finish);
      const ps::CellCertificate fast = ps::certify_cells(set, grid);
      const ps::CellCertificate checked = ps::certify_cells(set, grid, verify);
      EXPECT_EQ(full.abandoned, 0) << what;
      abandoned += checked.abandoned;
      mismatches += checked.abandon_mismatches;
      ASSERT_EQ(full.rho, fast.rho) << what;
      std::printf("%s: %zu cells, %ld judged cells abandoned\n", what.c_str(), fast.cells.size(), fast.abandoned);
      Tally tally;
      check_cells(set, fast, rng, 2, tally, what);
      EXPECT_EQ(tally.violations, 0) << what;
    }
  }
  EXPECT_GT(abandoned, 0);
  EXPECT_EQ(mismatches, 0);
}

TEST(CellSolver, CellsAtTheTopsOfSinAreAsTightOnBothSides) {
  // rho = +-pi/2 round to doubles a few 1e-17 inside the true extrema of sin.
  // A cell starting at the double pi/2 is monotone in sin (up to that sliver)
  // and must get the same affine and spike levels as its mirror image; they
  // were once refused there, and where the node's point solve puts the COR
  // on a support point (a square pulled at a corner, CoP on the diagonal
  // at a third: MIT rect1, contact 4) such a cell was left at the bracket
  // end omega = 0 instead of ~-7.9 rad/m. Symmetric about the diagonal: the
  // curve is smooth and symmetric about +-pi/2, so every cell near there must
  // be within a small excess of the point values at its ends, on both sides.
  pt::RandomCase c;
  geometry::Polygon square;
  for (auto [x, y] : {std::pair{0.045, 0.045}, {-0.045, 0.045}, {-0.045, -0.045}, {0.045, -0.045}})
    square.vertices.emplace_back(x, y);
  c.outline = {square};
  c.grid_spacing = 0.004;
  c.support = geometry::discretize_support(c.outline, c.grid_spacing);
  c.contact = geometry::Vec2(0.045, 0.045);
  c.cop = geometry::Vec2(0.015, 0.015);
  const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Exact, 1.0});
  ps::FastSolver fast(ps::FastOptions{kTol});
  const double h = 2.0 * M_PI / 800;  // an MIT table's cell width
  for (double top : {0.5 * M_PI, -0.5 * M_PI}) {
    std::vector<double> grid;
    for (int k = -3; k <= 3; ++k) grid.push_back(k == 0 ? top : top + k * h);
    const ps::CellCertificate cert = ps::certify_cells(set, grid);
    std::mt19937_64 rng(5);
    Tally tally;
    check_cells(set, cert, rng, 4, tally, "top " + std::to_string(top));
    EXPECT_EQ(tally.violations, 0);
    double worst = 0.0;
    for (size_t k = 0; k < cert.cells.size(); ++k) {
      const auto& cell = cert.cells[k];
      ASSERT_EQ(cell.status, ps::BoundStatus::Ok);
      const auto a = fast.solve(set, cert.rho[k]), b = fast.solve(set, cert.rho[k + 1]);
      const double hi = std::max(a.omega_hi, b.omega_hi), lo = std::min(a.omega_lo, b.omega_lo);
      const double excess = std::max({cell.upper.at(cert.rho[k]) - hi, cell.upper.at(cert.rho[k + 1]) - hi,
                                      lo - cell.lower.at(cert.rho[k]), lo - cell.lower.at(cert.rho[k + 1])});
      worst = std::max(worst, excess / (1.0 + std::max(std::abs(hi), std::abs(lo))));
      EXPECT_LT(excess, 0.05 + 0.005 * std::max(std::abs(hi), std::abs(lo)))
          << "cell [" << cert.rho[k] << ", " << cert.rho[k + 1] << "] kind " << static_cast<int>(cell.kind)
          << ": [" << cell.lower.at(cert.rho[k]) << ", " << cell.upper.at(cert.rho[k]) << "] vs points [" << lo
          << ", " << hi << "]";
    }
    std::printf("top %+.4f: %zu cells, worst excess over the end point values %.3g (relative to 1 + |omega|)\n", top,
                cert.cells.size(), worst);
  }
}

TEST(CellSolver, CellsNextToTheEquilibriaVanishThere) {
  // Sine cells: the certificate is nu sin(rho), so it is 0 at rho = 0 and pi
  // and the fits can keep f(0) = 0.
  const pt::RandomCase c = pt::random_case(3, 120);
  const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Exact, 1.0});
  const ps::CellCertificate cert = ps::certify_cells(set, uniform_grid(161));
  const std::vector<double>& grid = cert.rho;
  int touching = 0;
  for (size_t k = 0; k < cert.cells.size(); ++k) {
    const auto& cell = cert.cells[k];
    const bool touches = std::abs(std::sin(grid[k])) < 1e-9 || std::abs(std::sin(grid[k + 1])) < 1e-9;
    if (!touches) continue;
    ++touching;
    ASSERT_EQ(cell.kind, ps::CellKind::Sine) << "cell " << k;
    EXPECT_EQ(cell.upper.constant, 0.0);
    EXPECT_EQ(cell.lower.constant, 0.0);
    EXPECT_LE(cell.lower.sine * std::sin(0.5 * (grid[k] + grid[k + 1])),
              cell.upper.sine * std::sin(0.5 * (grid[k] + grid[k + 1])));
  }
  EXPECT_EQ(touching, 4);  // [-pi, .], [., 0], [0, .], [., pi]
}

TEST(CellSolver, ExcessFallsFourfoldPerHalvingWhereTheCurveIsSmooth) {
  // The excess of a constant cell over the point values at its ends is
  // O(delta^2) (docs/theory.md §9); measured on cells around rho = 1.1 of a random
  // convex plate, where no COR event is near.
  const pt::RandomCase c = pt::random_case(7, 150);
  const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Fraction, 0.5});
  ps::FastSolver fast(ps::FastOptions{1e-12});
  std::vector<double> excess;
  for (double delta : {0.02, 0.01, 0.005}) {
    const std::vector<double> grid{1.1 - delta, 1.1, 1.1 + delta};
    ps::CellOptions o;
    o.tolerance = 1e-12;
    o.max_refine_depth = 0;  // the relaxation itself, not the refinement
    o.affine_levels = 0;     // the constant form (affine cells: the tests below)
    const ps::CellCertificate cert = ps::certify_cells(set, grid, o);
    const auto a = fast.solve(set, 1.1), b = fast.solve(set, 1.1 + delta);
    excess.push_back(cert.cells[1].upper.at(1.1) - std::max(a.omega_hi, b.omega_hi));
    ASSERT_GE(excess.back(), -1e-9);
  }
  for (size_t k = 0; k + 1 < excess.size(); ++k) {
    const double ratio = excess[k] / excess[k + 1];
    EXPECT_GT(ratio, 2.5) << "delta halving " << k << ": " << excess[k] << " -> " << excess[k + 1];
    EXPECT_LT(ratio, 6.0) << "delta halving " << k << ": " << excess[k] << " -> " << excess[k + 1];
  }
}

TEST(CellSolver, EmptyClassIsReportedForEveryCell) {
  // CoP at a corner of the plate: no fraction-0.5 distribution has it.
  pt::RandomCase c = pt::random_case(2, 80);
  c.cop = c.outline[0].vertices[0] * 0.999 + c.contact * 0.001;
  const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Fraction, 0.5});
  const ps::CellCertificate cert = ps::certify_cells(set, uniform_grid(33));
  for (const auto& cell : cert.cells) EXPECT_EQ(cell.status, ps::BoundStatus::InfeasibleClass);
}

TEST(CellSolver, RejectsBadGrids) {
  const pt::RandomCase c = pt::random_case(2, 40);
  const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Exact, 1.0});
  EXPECT_THROW(ps::certify_cells(set, {0.0}), std::invalid_argument);
  EXPECT_THROW(ps::certify_cells(set, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ps::certify_cells(set, {-2.0, 0.0}), std::invalid_argument);
}

TEST(CellSolver, RefinementMakesCoarseGridsVanishAtTheEquilibria) {
  // On a coarse grid the cells next to rho = 0 and pi are too wide for the
  // sine form; the refined grid keeps every original node and adds halvings
  // until they qualify, and the certificate then holds on it too.
  std::mt19937_64 rng(99);
  Tally tally;
  for (uint64_t seed : {4u, 9u}) {
    const pt::RandomCase c = pt::random_case(seed, 100);
    const pm::SupportSet set = pt::support_set(c, BoundClass{ClassKind::Exact, 1.0});
    const std::vector<double> coarse = uniform_grid(9);
    const std::vector<double> grid = ps::refine_for_sine_cells(set, coarse);
    for (double r : coarse) EXPECT_TRUE(std::find(grid.begin(), grid.end(), r) != grid.end());
    EXPECT_TRUE(std::is_sorted(grid.begin(), grid.end()));
    const ps::CellCertificate cert = ps::certify_cells(set, grid);
    for (size_t k = 0; k < cert.cells.size(); ++k) {
      const bool touches = std::abs(std::sin(cert.rho[k])) < 1e-9 || std::abs(std::sin(cert.rho[k + 1])) < 1e-9;
      if (touches) {
        EXPECT_EQ(cert.cells[k].kind, ps::CellKind::Sine) << "seed " << seed << " cell " << k;
      }
    }
    check_cells(set, cert, rng, 20, tally, "refined seed " + std::to_string(seed));
  }
  EXPECT_EQ(tally.violations, 0);
}

// The node searches' Newton steps use the envelope-theorem derivative of the
// lifted relaxation, COR columns included (their costs +-R and positions R u_k
// move with omega). Against central differences on random polygons, both
// classes, both sides, where the COR columns carry mass: a wrong derivative
// only slows the search (every bracket end is an evaluation), which is why
// it went unnoticed; leaving the COR columns' terms out made Newton's steps
// ~2.4 times too long there.
TEST(CellSolver, NodeRelaxationDerivativeMatchesDifferences) {
  int with_cor_mass = 0, agree = 0, compared = 0;
  for (uint64_t seed = 0; seed < 12; ++seed) {
    const pt::RandomCase c = pt::random_case(7700 + seed, 200);
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Fraction, 0.5}}) {
      const pm::SupportSet s = pt::support_set(c, bc);
      for (int k = 0; k < 12; ++k) {
        const bool upper = k % 2 == 0;
        const double w = (k % 4 < 2 ? 1.0 : -1.0) * (0.8 + 0.25 * k);  // scaled omega: the COR at 1/|w|
        const double lo = std::min(0.0, 2.0 * w), hi = std::max(0.0, 2.0 * w);
        const auto at = ps::node_relaxation(s, c.rho, 0.02, 0.02, lo, hi, upper ? pullbounds::BoundSide::Upper : pullbounds::BoundSide::Lower, w, true);
        ASSERT_TRUE(at.ok) << seed << " " << k;
        if (!(at.cor_mass > 1e-3)) continue;
        ++with_cor_mass;
        const double h = 1e-6 * std::abs(w);
        const auto plus = ps::node_relaxation(s, c.rho, 0.02, 0.02, lo, hi, upper ? pullbounds::BoundSide::Upper : pullbounds::BoundSide::Lower, w + h, true);
        const auto minus = ps::node_relaxation(s, c.rho, 0.02, 0.02, lo, hi, upper ? pullbounds::BoundSide::Upper : pullbounds::BoundSide::Lower, w - h, true);
        ASSERT_TRUE(plus.ok && minus.ok);
        const double difference = (plus.value - minus.value) / (2.0 * h);
        ++compared;
        // A basis change inside [w - h, w + h] (a kink) may spoil a few.
        if (std::abs(difference - at.derivative) <= 1e-4 * (std::abs(difference) + 1e-3)) ++agree;
      }
    }
  }
  EXPECT_GT(with_cor_mass, 40);
  EXPECT_GE(agree, compared * 9 / 10) << agree << " of " << compared;
}
