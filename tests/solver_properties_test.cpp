// docs/theory.md §3-§4 properties, checked on both solvers where cheap enough; the fast
// solver's starts (coarse level, rho extrapolation) and its root search.
#include "geometry/shapes.h"
#include "geometry/discretize.h"
#include "solve/fast_solver.h"
#include "solve/frame_problem.h"
#include "solve/monotone_root.h"
#include "solve/reference_solver.h"
#include "support/bound_checks.h"
#include "support/random_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "support/solver_test_names.h"

namespace {
constexpr double kFastTol = 1e-10;
constexpr double kRefTol = 1e-7;
const BoundClass kExact{ClassKind::Exact, 1.0};
const BoundClass kPeshkin{ClassKind::Peshkin, 1.0};
BoundClass fraction(double f) { return {ClassKind::Fraction, f}; }

ps::BoundResult fast(const pm::SupportSet& s, double rho) {
  ps::FastSolver solver(ps::FastOptions{kFastTol});
  return solver.solve(s, rho);
}
ps::BoundResult ref(const pm::SupportSet& s, double rho) { return ps::solve_reference(s, rho); }

// Moment computed from the twist, independent of mechanics/moment.h.
double twist_moment(const pg::Vec2& x, double omega) {
  const double vx = -omega * x.y(), vy = 1.0 + omega * x.x();
  const double s = std::hypot(vx, vy);
  return s == 0 ? 0.0 : x.x() * (-vy / s) - x.y() * (-vx / s);
}

// Root of the non-increasing sum_i w_i g(x_i; omega) by plain bisection on [lo, hi].
double root_of(const std::vector<pg::Vec2>& x, const std::vector<double>& w, double lo, double hi) {
  auto M = [&](double om) {
    double m = 0;
    for (size_t i = 0; i < x.size(); ++i) m += w[i] * twist_moment(x[i], om);
    return m;
  };
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (M(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

TEST(SolverProperties, CopOnThePullLineGivesZero) {
  const pt::RandomCase c = pt::random_case(5, 120);
  for (double rho : {0.0}) {
    for (const auto& bc : {kExact, kPeshkin}) {
      const auto s = pt::support_set(c, bc);
      for (const auto& r : {fast(s, rho), ref(s, rho)}) {
        ASSERT_EQ(r.status, ps::BoundStatus::Ok);
        EXPECT_EQ(r.omega_lo, 0.0);
        EXPECT_EQ(r.omega_hi, 0.0);
      }
    }
  }
}

TEST(SolverProperties, FractionOneAllowsOnlyTheUniformDistribution) {
  int checked = 0;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    pt::RandomCase c = pt::random_case(100 + seed, 80);
    // f = 1 forces p_i = 1/N, so the CoP must be the mean of the points.
    pg::Vec2 mean = pg::Vec2::Zero();
    for (const auto& p : c.support) mean += p / static_cast<double>(c.support.size());
    c.cop = mean;
    if ((c.cop - c.contact).norm() < 1e-3) continue;
    const auto s = pt::support_set(c, fraction(1.0));
    const auto fp = ps::make_frame_problem(s, c.rho);
    std::vector<pg::Vec2> frame_pts;
    for (const auto& p : c.support) frame_pts.push_back(fp.frame.to_frame(p));
    const double w = fp.bracket_end();
    const double expected = root_of(frame_pts, std::vector<double>(frame_pts.size(), 1.0), std::min(0.0, w),
                                    std::max(0.0, w));
    if (fp.cor_inside(expected)) continue;  // then the COR points may carry mass too
    const auto r = fast(s, c.rho);
    ASSERT_EQ(r.status, ps::BoundStatus::Ok) << r.message;
    EXPECT_NEAR(r.omega_lo, expected, 1e-8) << seed;
    EXPECT_NEAR(r.omega_hi, expected, 1e-8) << seed;
    // Not checked on the reference: K_1 is a single point of the polytope, so an
    // exact LP on the rounded data (1/N, the mean) rightly calls it empty.
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(SolverProperties, TwoPointSupportHasAUniqueDistribution) {
  pg::Random rng(9);
  for (int i = 0; i < 60; ++i) {
    pm::SupportSet s;
    // Dyadic coordinates and t in {1/4, 1/2, 3/4}: the CoP is exactly on the
    // segment, so the reference's exact LP sees the unique distribution too.
    auto dyadic = [&] { return std::ldexp(static_cast<double>(rng.index(200) - 100), -11); };
    const pg::Vec2 a(dyadic(), dyadic()), b(dyadic(), dyadic());
    if ((a - b).norm() < 0.01) continue;
    const double t = 0.25 * (1 + rng.index(3));
    s.points = {a, b};
    s.cop = t * a + (1 - t) * b;
    s.contact = pg::Vec2(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    const double rho = rng.uniform(-3, 3);
    const auto fp = ps::make_frame_problem(s, rho);
    const double w = fp.bracket_end();
    const double expected = root_of({fp.frame.to_frame(a), fp.frame.to_frame(b)}, {t, 1 - t}, std::min(0.0, w),
                                    std::max(0.0, w));
    const auto r = fast(s, rho);
    ASSERT_EQ(r.status, ps::BoundStatus::Ok) << r.message;
    EXPECT_NEAR(r.omega_lo, expected, 1e-8 * (1 + std::abs(expected)));
    EXPECT_NEAR(r.omega_hi, expected, 1e-8 * (1 + std::abs(expected)));
    if (i % 10 == 0) {
      const auto rr = ref(s, rho);
      ASSERT_EQ(rr.status, ps::BoundStatus::Ok);
      EXPECT_NEAR(rr.omega_lo, expected, 2 * kRefTol);
      EXPECT_NEAR(rr.omega_hi, expected, 2 * kRefTol);
    }
  }
}

TEST(SolverProperties, MirrorSymmetryNegatesAndSwaps) {
  // Symmetric about the y axis, contact and CoP on it: rho -> -rho mirrors the frame.
  const pg::Region shapes[] = {{pg::rectangle(0.09, 0.06)}, {pg::ellipse(0.05, 0.03, 60)}};
  for (const auto& outline : shapes) {
    const auto support = pg::discretize_support(outline, 0.006);
    for (const auto& bc : {kExact, fraction(0.5), kPeshkin}) {
      // Contact (0, -0.03) is on both outlines (bottom edge / bottom vertex).
      const auto s = pm::make_support_set(support, outline, pg::Vec2(0, -0.03), pg::Vec2(0, 0.005), bc,
                                          pm::PeshkinDisc{40, 0.01});
      for (double rho : {0.3, 1.2, 2.0, 2.9}) {
        const auto p = fast(s, rho), m = fast(s, -rho);
        ASSERT_EQ(p.status, ps::BoundStatus::Ok);
        EXPECT_NEAR(p.omega_lo, -m.omega_hi, 1e-9) << bc.to_string() << " rho " << rho;
        EXPECT_NEAR(p.omega_hi, -m.omega_lo, 1e-9) << bc.to_string() << " rho " << rho;
      }
    }
  }
}

TEST(SolverProperties, NestedClassesOverRandomCases) {
  // fraction 0.5 inside fraction 0.25 inside exact inside peshkin, all well formed.
  int infeasible = 0, checked = 0;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    const pt::RandomCase c = pt::random_case(1000 + seed, 60 + static_cast<int>(seed % 5) * 40);
    const auto se = pt::support_set(c, kExact), sp = pt::support_set(c, kPeshkin);
    const auto re = fast(se, c.rho), rp = fast(sp, c.rho);
    ASSERT_TRUE(pt::WellFormed(se, c.rho, re, 0.0)) << seed;
    ASSERT_TRUE(pt::WellFormed(sp, c.rho, rp, 0.0)) << seed;
    EXPECT_TRUE(pt::Contains(rp, re, 2 * kFastTol)) << seed;
    ps::BoundResult outer = re;
    for (double f : {0.25, 0.5}) {
      const auto sf = pt::support_set(c, fraction(f));
      const auto rf = fast(sf, c.rho);
      if (rf.status == ps::BoundStatus::InfeasibleClass) {
        ++infeasible;
        break;  // a larger f is empty too
      }
      ASSERT_TRUE(pt::WellFormed(sf, c.rho, rf, 0.0)) << seed;
      EXPECT_TRUE(pt::Contains(outer, rf, 2 * kFastTol)) << seed << " f " << f;
      outer = rf;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 300);
  EXPECT_LT(infeasible, 150);
}

TEST(SolverProperties, ReferenceRespectsTheSameOrder) {
  for (uint64_t seed = 0; seed < 12; ++seed) {
    const pt::RandomCase c = pt::random_case(5000 + seed, 50);
    const auto re = ref(pt::support_set(c, kExact), c.rho);
    const auto rp = ref(pt::support_set(c, kPeshkin), c.rho);
    const auto rf = ref(pt::support_set(c, fraction(0.5)), c.rho);
    ASSERT_TRUE(pt::WellFormed(pt::support_set(c, kExact), c.rho, re, kRefTol));
    EXPECT_TRUE(pt::Contains(rp, re, 2 * kRefTol)) << seed;
    if (rf.status == ps::BoundStatus::Ok) {
      EXPECT_TRUE(pt::Contains(re, rf, 2 * kRefTol)) << seed;
    }
  }
}

TEST(SolverProperties, TriangleCornerHasNoHalfFractionDistribution) {
  // docs/theory.md §3: press-pull CoP at a triangle's corner contact: class K_0.5 is empty.
  const pg::Region tri{{{{0.045, 0.045}, {-0.0809, 0.045}, {0.045, -0.08087}}}};
  const auto support = pg::discretize_support(tri, 0.004);
  const pg::Vec2 corner(-0.0809, 0.045);
  const pg::Vec2 cop = 2.0 / 3.0 * pg::area_centroid(tri) + 1.0 / 3.0 * corner;
  const auto s = pm::make_support_set(support, tri, corner, cop, fraction(0.5), {});
  EXPECT_EQ(fast(s, 0.4).status, ps::BoundStatus::InfeasibleClass);
  EXPECT_EQ(ref(s, 0.4).status, ps::BoundStatus::InfeasibleClass);
  EXPECT_EQ(fast(s, 0.0).status, ps::BoundStatus::InfeasibleClass);
}

TEST(SolverProperties, DuplicatePointsAndCopOnTheOutline) {
  // Duplicated support and a CoP exactly on an edge: degenerate LPs, same answers.
  const pg::Region sq{pg::rectangle(0.08, 0.08)};
  auto support = pg::discretize_support(sq, 0.01);
  const auto doubled = [&] {
    auto d = support;
    d.insert(d.end(), support.begin(), support.end());
    return d;
  }();
  const pg::Vec2 contact(-0.04, -0.04), cop(0.04, 0.0);  // CoP on the right edge
  const auto s1 = pm::make_support_set(support, sq, contact, cop, kExact, {});
  const auto s2 = pm::make_support_set(doubled, sq, contact, cop, kExact, {});
  for (double rho : {-2.5, -1.0, 0.7, 2.2}) {
    const auto a = fast(s1, rho), b = fast(s2, rho), r = ref(s1, rho);
    EXPECT_TRUE(pt::SameInterval(a, b, 2 * kFastTol)) << rho;
    EXPECT_TRUE(pt::SameInterval(a, r, kFastTol + kRefTol)) << rho;
  }
}

TEST(SolverProperties, AReusedSolverForgetsThePreviousSetsCaps) {
  // One FastSolver on several support sets of the same size in turn (the same
  // points, exact then fraction classes, reused objects at one address)
  // answers as a fresh solver does on each.
  int compared = 0;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const pt::RandomCase c = pt::random_case(7000 + seed, 80);
    ps::FastSolver reused(ps::FastOptions{kFastTol});
    pm::SupportSet slot = pt::support_set(c, kExact);
    for (const BoundClass& bc : {kExact, fraction(0.5), fraction(0.25), kExact}) {
      slot = pt::support_set(c, bc);  // same address, same size, another class
      const auto r = reused.solve(slot, c.rho);
      const auto fresh = fast(slot, c.rho);
      ASSERT_EQ(r.status, fresh.status) << seed << " " << bc.to_string();
      if (r.status != ps::BoundStatus::Ok) continue;
      EXPECT_NEAR(r.omega_lo, fresh.omega_lo, 2 * kFastTol) << seed << " " << bc.to_string();
      EXPECT_NEAR(r.omega_hi, fresh.omega_hi, 2 * kFastTol) << seed << " " << bc.to_string();
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(SolverProperties, CoarseStartAgreesWithTheSearchWithoutIt) {
  // The coarse start (FastOptions::coarse_stride) only chooses where each
  // search begins: on random polygons, contacts, CoPs and rho with 300-900
  // points, every class, the bounds equal those of the solver without it to
  // the tolerance, and the coarse level was really used.
  ps::FastOptions plain{kFastTol};
  plain.coarse_stride = 0;
  int compared = 0, coarse_used = 0;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    const pt::RandomCase c = pt::random_case(9100 + seed, 300 + 25 * static_cast<int>(seed));
    for (const BoundClass& bc : {kExact, fraction(0.5), fraction(0.2)}) {
      const pm::SupportSet s = pt::support_set(c, bc);
      ps::FastSolver with(ps::FastOptions{kFastTol}), without(plain);
      const auto a = with.solve(s, c.rho);
      const auto b = without.solve(s, c.rho);
      ASSERT_EQ(a.status, b.status) << seed << " " << bc.to_string();
      EXPECT_EQ(b.coarse_evaluations, 0);
      if (static_cast<int>(s.points.size()) >= ps::FastOptions{}.coarse_min_points && a.status == ps::BoundStatus::Ok)
        coarse_used += a.coarse_evaluations > 0 ? 1 : 0;
      if (a.status != ps::BoundStatus::Ok) continue;
      EXPECT_NEAR(a.omega_lo, b.omega_lo, 2 * kFastTol) << seed << " " << bc.to_string();
      EXPECT_NEAR(a.omega_hi, b.omega_hi, 2 * kFastTol) << seed << " " << bc.to_string();
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);
  EXPECT_GT(coarse_used, 40);
}

TEST(SolverProperties, ScanCertificatesTakeTheDecisionsTheLpWouldTake) {
  // A COR-piece scan settled by weak duality (FastOptions::scan_certificates)
  // takes the decision its LP would take: on random polygons, contacts and
  // CoPs with 300-900 points, every class, 12 rho each, the bounds are
  // bit-identical with and without certificates, both for fresh solvers and
  // for solvers walking rho; fresh solvers solve exactly one LP fewer per
  // certified scan; and certificates do settle scans.
  ps::FastOptions off{kFastTol};
  off.scan_certificates = false;
  long certified = 0, compared = 0;
  for (uint64_t seed = 0; seed < 16; ++seed) {
    const pt::RandomCase c = pt::random_case(9500 + seed, 300 + 40 * static_cast<int>(seed));
    for (const BoundClass& bc : {kExact, fraction(0.5), fraction(0.2), kPeshkin}) {
      const pm::SupportSet s = pt::support_set(c, bc);
      ps::FastSolver walk_on(ps::FastOptions{kFastTol}), walk_off(off);
      for (int i = 0; i < 12; ++i) {
        const double rho = -3.0 + 6.0 * i / 11.0;
        ps::FastSolver fresh_on(ps::FastOptions{kFastTol}), fresh_off(off);
        const auto a = fresh_on.solve(s, rho), b = fresh_off.solve(s, rho);
        const auto wa = walk_on.solve(s, rho), wb = walk_off.solve(s, rho);
        ASSERT_EQ(a.status, b.status) << seed << " " << bc.to_string() << " " << rho;
        ASSERT_EQ(wa.status, wb.status) << seed << " " << bc.to_string() << " " << rho;
        EXPECT_EQ(b.certified_scans, 0);
        certified += a.certified_scans + wa.certified_scans;
        EXPECT_EQ(b.evaluations + b.coarse_evaluations - a.evaluations - a.coarse_evaluations, a.certified_scans)
            << seed << " " << bc.to_string() << " " << rho;
        if (a.status != ps::BoundStatus::Ok) continue;
        EXPECT_EQ(a.omega_lo, b.omega_lo) << seed << " " << bc.to_string() << " " << rho;
        EXPECT_EQ(a.omega_hi, b.omega_hi) << seed << " " << bc.to_string() << " " << rho;
        if (wa.status != ps::BoundStatus::Ok) continue;
        EXPECT_EQ(wa.omega_lo, wb.omega_lo) << seed << " " << bc.to_string() << " " << rho;
        EXPECT_EQ(wa.omega_hi, wb.omega_hi) << seed << " " << bc.to_string() << " " << rho;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(certified, 50);
}

TEST(SolverProperties, ASolverWalkingRhoAgreesWithFreshSolvers) {
  // A reused solver starts each end at the root extrapolated from its last
  // two solves; walking rho in steps (and once jumping back), it returns
  // what a fresh solver returns at every rho, and the starts save LP
  // evaluations overall.
  int compared = 0;
  long reused_evaluations = 0, fresh_evaluations = 0;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    const pt::RandomCase c = pt::random_case(9300 + seed, 400);
    for (const BoundClass& bc : {kExact, fraction(0.5)}) {
      const pm::SupportSet s = pt::support_set(c, bc);
      ps::FastSolver walker(ps::FastOptions{kFastTol});
      for (int i = 0; i <= 60; ++i) {
        const double rho = i == 45 ? -2.0 : -3.1 + 6.2 * i / 60.0;  // one jump back
        const auto a = walker.solve(s, rho);
        const auto b = fast(s, rho);
        ASSERT_EQ(a.status, b.status) << seed << " " << rho;
        if (a.status != ps::BoundStatus::Ok) continue;
        EXPECT_NEAR(a.omega_lo, b.omega_lo, 2 * kFastTol) << seed << " " << rho << " " << bc.to_string();
        EXPECT_NEAR(a.omega_hi, b.omega_hi, 2 * kFastTol) << seed << " " << rho << " " << bc.to_string();
        reused_evaluations += a.evaluations + a.coarse_evaluations;
        fresh_evaluations += b.evaluations + b.coarse_evaluations;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 600);
  EXPECT_LT(reused_evaluations, fresh_evaluations);
}

// The root search itself (solve/monotone_root.h) on functions whose root is
// known exactly.
TEST(MonotoneRoot, ANewtonStepThatRoundsToZeroStillStraddles) {
  // F(w) = r - w with r one ulp above the first iterate, and a reported
  // derivative steeper than F's slope (an LP's envelope derivative is the
  // current vertex's): the Newton step from the first iterate is below half
  // the spacing of doubles there, so w + step == w. The search must straddle
  // the root from w (2 evaluations); the rule it replaced bisected the
  // bracket down to the tolerance (29-112 evaluations here).
  const double w0 = 0.1, r = std::nextafter(w0, 1.0);
  for (const double steep : {2.0, 4.0, 51.0})
  for (const ps::RootEnd end : {ps::RootEnd::Lower, ps::RootEnd::Upper}) {
    auto eval = [&](double w) { return ps::RootEval{true, false, r - w, -steep}; };
    ps::RootSearch search;
    search.tolerance = 1e-10;
    int evaluations = 0;
    const ps::RootOutcome o = ps::find_monotone_root(eval, end, 0.0, 1.0, true, true, w0, search, evaluations);
    ASSERT_EQ(o.status, ps::BoundStatus::Ok);
    EXPECT_LE(evaluations, 3) << steep;
    // The outer side of a bracket of width <= tolerance around r.
    if (end == ps::RootEnd::Lower) {
      EXPECT_LE(o.root, r);
      EXPECT_GE(o.root, r - search.tolerance);
    } else {
      EXPECT_GE(o.root, r);
      EXPECT_LE(o.root, r + search.tolerance);
    }
  }
}

TEST(MonotoneRoot, ARootAtAJumpTakesFewEvaluations) {
  // Non-increasing F with a downward jump at J (the COR leaving the region
  // does this to m_max): the root is J itself. Told where F may jump, the
  // search brackets J in a few evaluations; roots away from the jump are
  // found as before; without the hint it bisects (the old behaviour).
  const double J = 0.3141592653589793;
  struct Case {
    double root;
    std::function<double(double)> f;
  };
  const std::vector<Case> cases{
      {J, [&](double w) { return w < J ? 1.0 - w : -0.5 - w; }},   // root at the jump
      {0.7, [&](double w) { return w < J ? 2.0 - w : 0.7 - w; }},  // root right of it
      {0.2, [&](double w) { return w < J ? 0.2 - w : -1.0 - w; }}};  // root left of it
  const double jumps[] = {J};
  for (const Case& c : cases) {
    auto eval = [&](double w) { return ps::RootEval{true, false, c.f(w), -1.0}; };
    ps::RootSearch with;
    with.tolerance = 1e-10;
    with.jumps = jumps;
    with.jump_count = 1;
    ps::RootSearch without = with;
    without.jump_count = 0;
    int with_evals = 0, without_evals = 0;
    const auto a = ps::find_monotone_root(eval, ps::RootEnd::Upper, 0.0, 1.0, true, false, NAN, with, with_evals);
    const auto b = ps::find_monotone_root(eval, ps::RootEnd::Upper, 0.0, 1.0, true, false, NAN, without, without_evals);
    ASSERT_EQ(a.status, ps::BoundStatus::Ok);
    ASSERT_EQ(b.status, ps::BoundStatus::Ok);
    EXPECT_GE(a.root, c.root);
    EXPECT_LE(a.root, c.root + with.tolerance);
    EXPECT_GE(b.root, c.root);
    EXPECT_LE(b.root, c.root + with.tolerance);
    EXPECT_LE(with_evals, 8) << c.root;
    if (c.root == J) {
      EXPECT_GT(without_evals, 20);  // bisection down to 1e-10
    }
  }
}
