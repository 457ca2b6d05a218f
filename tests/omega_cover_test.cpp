// The covering proof beyond each end (omega_cover.h): break-it tests against
// a slow independent method (support/cor_oracle.h: CGAL's exact LP with the
// COR columns, moments written from the definitions). Where it is hardest:
// the CoP from h/1000 to h from the contact, on a support point, on the
// outline, press-pull weights 0.9 to 0.9999, rho next to 0 and pi, tiny
// (~1 mm) and large (~1 m) objects, every class. A reported end is unsafe
// when the oracle finds an omega beyond it with the feasible sign
// (m_min <= 0 beyond omega_lo, m_max >= 0 beyond omega_hi).
#include "geometry/cop_rules.h"
#include "geometry/discretize.h"
#include "geometry/shapes.h"
#include "cells/cell_solver.h"
#include "online/online_object.h"
#include "solve/fast_solver.h"
#include "solve/frame_problem.h"
#include "solve/omega_cover.h"
#include "solve/reference_solver.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"
#include "support/cor_oracle.h"
#include "support/cor_probe.h"
#include "support/fresh_dir.h"
#include "support/run_command.h"
#include "support/random_cases.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "support/solver_test_names.h"

namespace {

constexpr double kTol = 1e-10;
using pt::beyond;  // support/cor_probe.h: 4 tolerances and 1e-9 relative

// The public example of docs/theory.md §4.3 (support/random_cases.h).
pm::SupportSet square_near_contact(double weight, const BoundClass& bc = {ClassKind::Exact, 1.0}) {
  return pt::square_near_contact(weight, bc);
}

using pt::probe;
using pt::Verdict;

geometry::Vec2 toward(const geometry::Vec2& from, const geometry::Vec2& to, double distance) {
  return from + distance * (to - from) / (to - from).norm();
}

using pt::scaled;

}  // namespace

TEST(OmegaCover, PublicExampleEndsAreTheOraclesAndTheMonotoneSearchMissesIt) {
  const pm::SupportSet set = square_near_contact(0.99);
  const double rho = 0.14;
  const pt::CorOracle oracle(set, rho);
  // The far piece of docs/theory.md §4.3 exists in the oracle: m_min < 0 at -400.
  ASSERT_LT(*oracle.extreme(-400.0, false), 0.0);
  ASSERT_GT(*oracle.extreme(-430.0, false), 0.0);
  ps::FastOptions off{kTol};
  off.cover = false;
  const ps::BoundResult monotone = ps::FastSolver(off).solve(set, rho);
  ps::ReferenceOptions paper;
  paper.cover = false;
  const ps::BoundResult algorithm1 = ps::solve_reference(set, rho, paper);
  // The gap itself (so this test can fail): both monotone searches stop early.
  EXPECT_GT(monotone.omega_lo, -300.0);
  EXPECT_GT(algorithm1.omega_lo, -300.0);
  const ps::BoundResult fast = ps::FastSolver(ps::FastOptions{kTol}).solve(set, rho);
  const ps::BoundResult ref = ps::solve_reference(set, rho);
  for (const ps::BoundResult& r : {fast, ref}) {
    ASSERT_EQ(r.status, ps::BoundStatus::Ok);
    EXPECT_TRUE(r.proven);
    EXPECT_LE(r.omega_lo, -429.8);
    EXPECT_GE(r.omega_lo, -429.9);  // tight: the oracle's sign change is at -429.835
    EXPECT_GE(r.cover_moves, 1);
  }
  // Tight to the tolerance: the oracle has m_min <= 0 just inside the end.
  EXPECT_LE(*oracle.extreme(fast.omega_lo + 1e-6, false), 0.0);
  std::mt19937_64 rng(1);
  Verdict v;
  probe(set, rho, fast.omega_lo, fast.omega_hi, rng, 12, v, "fast", 64);
  probe(set, rho, ref.omega_lo, ref.omega_hi, rng, 12, v, "reference", 16);
  EXPECT_EQ(v.unsafe, 0) << v.first;
  Verdict before;
  probe(set, rho, monotone.omega_lo, monotone.omega_hi, rng, 12, before, "monotone", 64);
  EXPECT_GT(before.unsafe, 0);  // the oracle sees the gap the covering closes
}

TEST(OmegaCover, NoUnsafeEndNearTheContactOverRandomPolygons) {
  // The CoP at h/1000 .. h from the contact, toward the centroid; every
  // class; rho random, next to 0 and pi, and 0.14; three object scales.
  std::mt19937_64 rng(20261224);
  Verdict after, before;
  long solves = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    pt::RandomCase c = pt::random_case(seed, 60);
    const geometry::Vec2 centroid = geometry::area_centroid(c.outline);
    for (double share : {1e-3, 1e-2, 0.1, 1.0}) {
      c.cop = toward(c.contact, centroid, share * c.grid_spacing);
      if (!geometry::contains(c.outline, c.cop)) continue;
      for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Fraction, 0.5},
                                   BoundClass{ClassKind::Peshkin, 1.0}}) {
        const double k = std::array<double, 3>{1.0, 1e-3 / 0.05, 1.0 / 0.05}[(seed + static_cast<int>(bc.kind)) % 3];
        const pm::SupportSet set = scaled(pt::support_set(c, bc), k);
        std::uniform_real_distribution<double> u(-M_PI, M_PI);
        for (double rho : {u(rng), 1e-8, M_PI - 1e-8, 0.14}) {
          const ps::BoundResult fast = ps::FastSolver(ps::FastOptions{kTol}).solve(set, rho);
          if (fast.status == ps::BoundStatus::InfeasibleClass) continue;
          ASSERT_EQ(fast.status, ps::BoundStatus::Ok) << fast.message << " seed " << seed << " d/h " << share << " "
                                                      << bc.to_string() << " scale " << k << " rho " << rho;
          ++solves;
          const std::string what = "seed " + std::to_string(seed) + " d/h " + std::to_string(share) + " " +
                                   bc.to_string() + " scale " + std::to_string(k);
          probe(set, rho, fast.omega_lo, fast.omega_hi, rng, 3, after, what);
          ps::FastOptions off{kTol};
          off.cover = false;
          const ps::BoundResult monotone = ps::FastSolver(off).solve(set, rho);
          probe(set, rho, monotone.omega_lo, monotone.omega_hi, rng, 3, before, what);
        }
      }
    }
  }
  std::printf("near-contact random polygons: %ld solves, %ld oracle probes, unsafe %ld (without the covering: %ld, "
              "worst %.3g rad/m)\n",
              solves, after.probes, after.unsafe, before.unsafe, before.worst);
  EXPECT_GT(solves, 100);
  EXPECT_EQ(after.unsafe, 0) << after.first;
}

TEST(OmegaCover, NoUnsafeEndAtPressPullWeightsUpTo09999) {
  std::mt19937_64 rng(7);
  Verdict after;
  for (double weight : {0.9, 0.99, 0.999, 0.9999})
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Fraction, 0.25}}) {
      const pm::SupportSet set = square_near_contact(weight, bc);
      for (double rho : {0.14, 1.2, 2.5, -0.7}) {
        const ps::BoundResult r = ps::FastSolver(ps::FastOptions{kTol}).solve(set, rho);
        if (r.status == ps::BoundStatus::InfeasibleClass) continue;
        ASSERT_EQ(r.status, ps::BoundStatus::Ok) << r.message;
        probe(set, rho, r.omega_lo, r.omega_hi, rng, 2, after,
              "weight " + std::to_string(weight) + " " + bc.to_string());
      }
    }
  EXPECT_EQ(after.unsafe, 0) << after.first;
}

TEST(OmegaCover, CopOnASupportPointOnTheOutlineAndOnThePullLine) {
  std::mt19937_64 rng(11);
  Verdict after;
  for (uint64_t seed = 5; seed <= 7; ++seed) {
    pt::RandomCase c = pt::random_case(seed, 60);
    // The support point nearest the contact (not the contact itself), and a
    // point of the outline one grid step along it from its first vertex.
    geometry::Vec2 nearest = c.support[0];
    for (const auto& p : c.support)
      if ((p - c.contact).norm() > 1e-9 && (p - c.contact).norm() < (nearest - c.contact).norm()) nearest = p;
    const geometry::Vec2 on_outline = geometry::point_at_arc_length(c.outline[0], c.grid_spacing);
    for (const geometry::Vec2& cop : {nearest, on_outline}) {
      if ((cop - c.contact).norm() < 1e-9) continue;
      c.cop = cop;
      for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Peshkin, 1.0}}) {
        const pm::SupportSet set = pt::support_set(c, bc);
        for (double rho : {0.0, 0.3, -2.0, M_PI}) {
          const ps::BoundResult r = ps::FastSolver(ps::FastOptions{kTol}).solve(set, rho);
          ASSERT_NE(r.status, ps::BoundStatus::Failed) << r.message;
          if (r.status != ps::BoundStatus::Ok) continue;
          if (rho == 0.0) {
            EXPECT_EQ(r.omega_lo, 0.0);  // CoP on the pull line: Omega = {0}
            EXPECT_EQ(r.omega_hi, 0.0);
            continue;
          }
          probe(set, rho, r.omega_lo, r.omega_hi, rng, 2, after, "seed " + std::to_string(seed));
        }
      }
    }
  }
  EXPECT_EQ(after.unsafe, 0) << after.first;
}

TEST(OmegaCover, ABoundDoesNotDependOnTheOtherRhoOfTheCall) {
  // Ascending, descending and one fresh solver per rho: the covering proves
  // each end outermost, so the answers agree to the tolerance (steps over
  // unprovable stretches included), where warm starts used to land in
  // different pieces (thousands of rad/m apart on this configuration).
  const pm::SupportSet set = square_near_contact(0.99);
  std::vector<double> rho;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 120; ++k) rho.push_back(u(rng));
  std::sort(rho.begin(), rho.end());
  ps::FastSolver up(ps::FastOptions{kTol}), down(ps::FastOptions{kTol});
  std::vector<ps::BoundResult> asc, desc(rho.size());
  for (double r : rho) asc.push_back(up.solve(set, r));
  for (size_t k = rho.size(); k-- > 0;) desc[k] = down.solve(set, rho[k]);
  double worst = 0.0;
  for (size_t k = 0; k < rho.size(); ++k) {
    const ps::BoundResult single = ps::FastSolver(ps::FastOptions{kTol}).solve(set, rho[k]);
    for (const ps::BoundResult* r : {&asc[k], &desc[k]}) {
      ASSERT_EQ(r->status, ps::BoundStatus::Ok);
      const double slack = 4 * kTol + 1e-9 * std::abs(single.omega_lo) + 1e-9 * std::abs(single.omega_hi);
      const double d = std::max(std::abs(r->omega_lo - single.omega_lo), std::abs(r->omega_hi - single.omega_hi));
      worst = std::max(worst, d);
      EXPECT_LE(d, slack) << "rho " << rho[k];
    }
  }
  std::printf("array vs single, ascending vs descending: worst %.3g rad/m over %zu rho\n", worst, rho.size());
}

TEST(OmegaCover, IntervalProofsNeverCoverAFeasibleOmega) {
  // prove_interval is the certificate itself: on random intervals of the
  // public example's bracket, whenever it claims an interval, the oracle
  // must find the infeasible sign at random omegas inside it.
  const pm::SupportSet set = square_near_contact(0.99);
  const double rho = 0.14;
  const ps::FrameProblem fp = ps::make_frame_problem(set, rho);
  const pt::CorOracle oracle(set, rho);
  ps::OmegaCover cover;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double A = oracle.bracket_lo();
  int proven = 0, checked = 0;
  for (int k = 0; k < 60; ++k) {
    const double a = A * u(rng), width = std::abs(A) * std::pow(10.0, -6.0 * u(rng));
    const double lo = std::max(A, a - width), hi = std::min(-1e-9, a);
    if (!(lo < hi)) continue;
    for (const pullbounds::solve::RootEnd which : {ps::RootEnd::Lower, ps::RootEnd::Upper}) {
      if (!cover.prove_interval(fp, which, lo * fp.scale, hi * fp.scale)) continue;
      ++proven;
      for (double t : {0.0, u(rng), 1.0}) {
        const double w = lo + t * (hi - lo);
        const double m = *oracle.extreme(w, which == ps::RootEnd::Upper);
        ++checked;
        if (which == ps::RootEnd::Lower)
          EXPECT_GT(m, 0.0) << "[" << lo << ", " << hi << "] at " << w;
        else
          EXPECT_LT(m, 0.0) << "[" << lo << ", " << hi << "] at " << w;
      }
    }
  }
  EXPECT_GT(proven, 10);
  std::printf("interval proofs: %d proven, %d oracle checks\n", proven, checked);
}

TEST(OmegaCover, CertifiedCellsHoldNearTheContact) {
  // Cells of the public example's configuration and of a random near-contact
  // polygon, at dense random rho: every proven point solve (itself checked
  // against the oracle above) lies inside its cell, and the oracle finds the
  // infeasible sign beyond the cell's interval at random rho of the cell.
  struct Config {
    std::string name;
    pm::SupportSet set;
    bool known_gap;  // the monotone scan's cells are known to miss the far piece here
  };
  pt::RandomCase c = pt::random_case(3, 60);
  c.cop = toward(c.contact, geometry::area_centroid(c.outline), 0.01 * c.grid_spacing);
  const std::vector<Config> configs{{"rect1 w 0.99", square_near_contact(0.99), true},
                                    {"random d = h/100", pt::support_set(c, BoundClass{ClassKind::Exact, 1.0}), false}};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const Config& cfg : configs) {
    // A table's spacing (2 pi / 800) over the stretch where the monotone
    // searches miss the far piece (rho in [0.137, 0.144] for rect1).
    std::vector<double> grid;
    for (int i = 0; i <= 24; ++i) grid.push_back(0.06 + 2.0 * M_PI / 800 * i);
    // The stretch at 64 times the table's spacing (the narrowest cells the
    // refinement makes), without refinement, with and without the covering:
    // without it the node searches stop at the near piece there; then the
    // table's spacing with the covering and the default refinement.
    std::vector<double> fine_grid;
    for (int i = 0; i <= 256; ++i) fine_grid.push_back(0.13 + 2.0 * M_PI / 51200 * i);
    struct Run {
      bool cover, fine;
    };
    for (const Run run : {Run{false, true}, Run{true, true}, Run{true, false}}) {
      const bool cover = run.cover;
      ps::CellOptions options;
      options.cover = cover;
      if (run.fine) options.max_refine_depth = options.max_gross_depth = 0;
      const ps::CellCertificate cert = ps::certify_cells(cfg.set, run.fine ? fine_grid : grid, options);
      ps::FastSolver fast(ps::FastOptions{kTol});
      long points = 0, outside = 0;
      double worst = 0.0;
      Verdict oracle;
      for (size_t k = 0; k < cert.cells.size(); ++k) {
        const ps::CellResult& cell = cert.cells[k];
        ASSERT_EQ(cell.status, ps::BoundStatus::Ok) << cfg.name << " cell " << k << ": " << cert.message;
        const double a = cert.rho[k], b = cert.rho[k + 1];
        for (int s = 0; s < 12; ++s) {
          const double rho = s == 0 ? a : s == 1 ? b : a + u(rng) * (b - a);
          const ps::BoundResult r = fast.solve(cfg.set, rho);
          ASSERT_EQ(r.status, ps::BoundStatus::Ok);
          const double up = cell.upper.at(rho), lo = cell.lower.at(rho);
          const double excess = std::max(r.omega_hi - up, lo - r.omega_lo);
          ++points;
          if (excess > 4 * kTol + 1e-9 * std::max(std::abs(up), std::abs(lo))) {
            ++outside;
            worst = std::max(worst, excess);
          }
          if (cover && s == 2) probe(cfg.set, rho, lo, up, rng, 2, oracle, cfg.name + " cell " + std::to_string(k));
        }
      }
      std::printf("%s cells (%s covering, %s grid): %zu cells, %ld dense point solves, %ld outside (worst %.3g rad/m), "
                  "%ld covers, %ld cover LPs, %ld unproven\n",
                  cfg.name.c_str(), cover ? "with" : "without", run.fine ? "fine" : "table", cert.cells.size(), points,
                  outside, worst, cert.covers,
                  cert.cover_lps, cert.unproven_covers);
      if (cover) {
        EXPECT_EQ(outside, 0) << cfg.name;
        EXPECT_EQ(oracle.unsafe, 0) << oracle.first;
      } else if (cfg.known_gap) {
        EXPECT_GT(outside, 0) << cfg.name << ": the gap this test is built to see";
      }
    }
  }
}
TEST(OmegaCover, CopOnTheOutlineNeverFailsThroughTheOnlineApi) {
  // Found by a review: with the CoP on the outline, a COR column nearly
  // collinear with the CoP's edge made pivots singular and Object::bounds
  // threw "failed (numerical)". Valid input gives bounds (a bracket's outer
  // side where an evaluation inside an established bracket cannot be made).
  struct Config {
    geometry::Region region;
    geometry::Vec2 contact, cop;
  };
  const std::vector<Config> configs{
      {{geometry::rectangle(0.09, 0.09)}, {-0.045, -0.027166930677336762}, {0.040744215107907586, 0.045}},
      {{geometry::rectangle(0.075, 0.05)}, {0.031722801011342706, -0.025}, {0.027193286113141445, 0.025}},
      {{geometry::rectangle(0.075, 0.05)}, {-0.0375, -0.004324426197725686}, {0.009249174736739883, 0.025}}};
  std::vector<double> rho;
  for (int j = 0; j <= 800; ++j) rho.push_back(-M_PI + j * ((M_PI - -M_PI) / 800));  // numpy's linspace
  for (const Config& c : configs) {
    pullbounds::online::ObjectOptions options;
    options.cop = pullbounds::online::CopChoice::at(c.cop);
    const pullbounds::online::Object object({c.region[0].vertices}, options);
    for (const BoundClass& bc : {BoundClass{ClassKind::Exact, 1.0}, BoundClass{ClassKind::Peshkin, 1.0}}) {
      const pullbounds::online::CurveBounds b = object.bounds(c.contact, rho, bc, {});
      for (size_t j = 0; j < rho.size(); ++j) {
        ASSERT_EQ(b.status[j], ps::BoundStatus::Ok) << bc.to_string() << " rho " << rho[j];
        ASSERT_LE(b.omega_lo[j], b.omega_hi[j]);
      }
    }
  }
}

TEST(OmegaCover, PublicExampleThroughEveryEntryPoint) {
  namespace pt2 = pullbounds::test;
  const std::string bin = PULLBOUNDS_BIN_DIR;
  // The query CLI: the bound, and the near-contact advice on stderr.
  const pt2::RunResult q = pt2::run_command(
      bin + "/pullbounds-query --polygon '-0.045,-0.045 0.045,-0.045 0.045,0.045 -0.045,0.045' --contact "
            "-0.009,-0.045 --rho 0.14 --class exact --grid-spacing 0.004 --cop press_pull:0.99");
  ASSERT_EQ(q.code, 0) << q.out;
  EXPECT_NE(q.out.find("warning: the CoP is"), std::string::npos) << q.out;
  const size_t at = q.out.find("\"omega_lo\":");
  ASSERT_NE(at, std::string::npos) << q.out;
  EXPECT_LE(std::stod(q.out.substr(at + 11)), -429.8) << q.out;
  // The online API.
  pullbounds::online::ObjectOptions options;
  options.cop = pullbounds::online::CopChoice::press_pull(0.99);
  const pullbounds::online::Object object({geometry::rectangle(0.09, 0.09).vertices}, options);
  EXPECT_FALSE(object.advice({-0.009, -0.045}).empty());
  const pullbounds::online::Object centred({geometry::rectangle(0.09, 0.09).vertices});
  EXPECT_TRUE(centred.advice({-0.009, -0.045}).empty());  // the centroid is 45 mm away
  const pullbounds::online::CurveBounds online = object.bounds({-0.009, -0.045}, {0.14}, {ClassKind::Exact, 1.0});
  EXPECT_LE(online.omega_lo[0], -429.8);
  // A table built by the stage binaries: its fit and certified curve lie
  // below the oracle's feasible omegas over [0.137, 0.144], where the
  // monotone searches' table was unsafe by up to 136 rad/m.
  const std::filesystem::path dir = pt2::fresh_dir("near_contact");
  const std::string config = std::string(PULLBOUNDS_SOURCE_DIR) + "/tests/data/near_contact.yaml";
  const std::string table = (dir / "near_contact.h5").string();
  const pt2::RunResult built = pt2::run_command("(" + bin + "/pullbounds-sweep " + config + " -o " +
                                                (dir / "s.h5").string() + " && " + bin + "/pullbounds-fit " + config +
                                                " " + (dir / "s.h5").string() + " -o " + table + " && " + bin +
                                                "/pullbounds-verify " + table + ")");
  ASSERT_EQ(built.code, 0) << built.out;
  EXPECT_NE(built.out.find("pullbounds-sweep: warning: "), std::string::npos) << built.out;
  const pullbounds::Table t = pullbounds::Table::open(table);
  const pullbounds::BoundCurves& curves = t.curves("rect1", 0, "exact");
  const pullbounds::BoundPropagator propagator(curves);
  const pm::SupportSet set = square_near_contact(0.99);
  std::mt19937_64 rng(23);
  Verdict v;
  for (int k = 0; k <= 14; ++k) {
    const double rho = 0.137 + 0.0005 * k;
    const double certified = propagator.certified_lower().value(rho);
    if (std::abs(rho - 0.14) < 1e-12) {
      EXPECT_LE(certified, -429.8);
    }
    probe(set, rho, certified, propagator.certified_upper().value(rho), rng, 2, v, "table");
  }
  EXPECT_EQ(v.unsafe, 0) << v.first;
}
