// Online bounds: an outline in, bounds out, without a config or a
// table. Checked against the independent reference LP (CGAL), against the
// analytic CoP rules, for thread-count independence, for certified cells that
// contain dense random point solves, for in-memory fits that dominate the
// point solves everywhere we probe, and for a clear error on every rule.
#include "online/online_object.h"
#include "pullbounds/cell_domination.h"
#include "pullbounds/planner.h"
#include "solve/fast_solver.h"
#include "solve/reference_solver.h"
#include "support/random_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>

namespace po = pullbounds::online;
namespace pm = pullbounds::mechanics;
namespace ps = pullbounds::solve;
namespace pt = pullbounds::testing;
using po::Vec2;

namespace {

std::vector<std::vector<Vec2>> rectangle(double w, double h) {
  return {{{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}}};
}

std::vector<std::vector<Vec2>> outline_of(const pt::RandomCase& c) {
  std::vector<std::vector<Vec2>> out;
  for (const auto& p : c.outline) out.push_back(p.vertices);
  return out;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST(OnlineObject, AgreesWithTheReferenceSolverOnRandomObjects) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  int compared = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const pt::RandomCase c = pt::random_case(seed, 80);
    po::ObjectOptions o;
    o.grid_spacing = c.grid_spacing;
    o.cop = po::CopChoice::at(c.cop);
    const po::Object object(outline_of(c), o);
    for (const char* cls : {"exact", "fraction:0.5"}) {
      const pm::BoundClass bc = pm::parse_bound_class(cls);
      std::vector<double> rho{0.0, M_PI, 1e-7, -M_PI + 1e-7};
      for (int k = 0; k < 4; ++k) rho.push_back(angle(rng));
      const po::CurveBounds b = object.bounds(c.contact, rho, bc);
      ASSERT_EQ(b.omega_lo.size(), rho.size());
      const pm::SupportSet set = object.support_set(c.contact, bc);
      for (size_t j = 0; j < rho.size(); ++j) {
        const ps::BoundResult r = ps::solve_reference(set, rho[j], ps::ReferenceOptions{1e-9});
        ASSERT_EQ(r.status, b.status[j]) << "seed " << seed << " " << cls << " rho " << rho[j];
        if (r.status != ps::BoundStatus::Ok) {
          EXPECT_TRUE(std::isnan(b.omega_lo[j]) && std::isnan(b.omega_hi[j]));
          continue;
        }
        const double tol = 1e-7 * (1.0 + std::abs(r.omega_lo) + std::abs(r.omega_hi));
        EXPECT_NEAR(b.omega_lo[j], r.omega_lo, tol) << "seed " << seed << " " << cls << " rho " << rho[j];
        EXPECT_NEAR(b.omega_hi[j], r.omega_hi, tol) << "seed " << seed << " " << cls << " rho " << rho[j];
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 40);
}

TEST(OnlineObject, ResultsDoNotDependOnTheThreadCount) {
  const po::Object object(rectangle(0.08, 0.05));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  std::vector<double> rho(61);
  for (double& r : rho) r = angle(rng);  // any order, beyond +-pi too
  for (const char* cls : {"exact", "fraction:0.5", "peshkin"}) {
    po::CurveOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const auto a = object.bounds({0.04, 0.01}, rho, pm::parse_bound_class(cls), one);
    const auto b = object.bounds({0.04, 0.01}, rho, pm::parse_bound_class(cls), two);
    for (size_t j = 0; j < rho.size(); ++j) {
      EXPECT_EQ(std::memcmp(&a.omega_lo[j], &b.omega_lo[j], sizeof(double)), 0) << cls << " " << j;
      EXPECT_EQ(std::memcmp(&a.omega_hi[j], &b.omega_hi[j], sizeof(double)), 0) << cls << " " << j;
    }
    EXPECT_EQ(a.evaluations, b.evaluations);
  }
}

TEST(OnlineObject, CopRulesAndSupportFollowTheirDefinitions) {
  // A rectangle centred off the origin, its edges half-way between grid
  // lines (x in [-10.5 h, 14.5 h], y in [-12.5 h, 2.5 h], h = 4 mm), so no
  // grid point is on an edge: centroid (0.008, -0.02).
  std::vector<std::vector<Vec2>> r = rectangle(0.1, 0.06);
  for (auto& v : r[0]) v += Vec2(0.008, -0.02);
  po::ObjectOptions o;
  o.cop = po::CopChoice::press_pull(1.0 / 3.0);
  const po::Object object(r, o);
  EXPECT_NEAR((object.centroid() - Vec2(0.008, -0.02)).norm(), 0.0, 1e-15);
  const Vec2 contact(0.058, -0.02);
  const Vec2 expected = (2.0 / 3.0) * Vec2(0.008, -0.02) + (1.0 / 3.0) * contact;
  EXPECT_NEAR((object.cop(contact) - expected).norm(), 0.0, 1e-15);
  // docs/theory.md §3 counts: grid points k h strictly inside (k = -10..14 in x, -12..2
  // in y) plus every edge split into ceil(length / h) parts.
  size_t outline_points = 0;
  for (size_t i = 0; i < 4; ++i)
    outline_points += static_cast<size_t>(std::ceil((r[0][(i + 1) % 4] - r[0][i]).norm() / 0.004));
  EXPECT_EQ(object.support_points().size(), size_t{25 * 15} + outline_points);
  // The same polygon clockwise gives the same object.
  std::vector<std::vector<Vec2>> cw{{r[0].rbegin(), r[0].rend()}};
  const po::Object reversed(cw, o);
  EXPECT_EQ(reversed.support_points().size(), object.support_points().size());
}

TEST(OnlineObject, EveryRuleHasAClearError) {
  const auto bowtie = std::vector<std::vector<Vec2>>{{{0, 0}, {0.1, 0.1}, {0.1, 0}, {0, 0.1}}};
  EXPECT_NE(message_of([&] { po::Object o(bowtie); }).find("outline[0]: polygon is not simple"), std::string::npos);
  EXPECT_NE(message_of([] { po::Object o({{{0, 0}, {1, 0}}}); }).find("at least 3 vertices"), std::string::npos);
  EXPECT_NE(message_of([] { po::Object o({{{0, 0}, {1e3, 0}, {0, 1}}}); }).find("100 m"), std::string::npos);
  EXPECT_NE(message_of([] { po::Object o({}); }).find("outline: give at least one polygon"), std::string::npos);
  po::ObjectOptions h;
  h.grid_spacing = 0.0;
  EXPECT_NE(message_of([&] { po::Object o(rectangle(0.1, 0.1), h); }).find("grid_spacing = 0: must be in"),
            std::string::npos);
  h.grid_spacing = 1e-5;
  EXPECT_NE(message_of([&] { po::Object o(rectangle(0.1, 0.1), h); }).find("limit is 200000"), std::string::npos);
  h.grid_spacing = std::nan("");
  EXPECT_NE(message_of([&] { po::Object o(rectangle(0.1, 0.1), h); }).find("grid_spacing"), std::string::npos);
  po::ObjectOptions w;
  w.cop = po::CopChoice::press_pull(1.0);
  EXPECT_NE(message_of([&] { po::Object o(rectangle(0.1, 0.1), w); }).find("[0, 1)"), std::string::npos);
  po::ObjectOptions far;
  far.cop = po::CopChoice::at({0.2, 0.0});
  EXPECT_NE(message_of([&] { po::Object o(rectangle(0.1, 0.1), far); }).find("convex hull"), std::string::npos);

  const po::Object box(rectangle(0.1, 0.1));
  const auto exact = pm::parse_bound_class("exact");
  EXPECT_NE(message_of([&] { box.bounds({0.2, 0.0}, {0.1}, exact); }).find("lies outside the object"),
            std::string::npos);
  EXPECT_NE(message_of([&] { box.bounds({0.0, 0.0}, {0.1}, exact); }).find("coincides with the contact"),
            std::string::npos);
  EXPECT_NE(message_of([&] { box.bounds({0.05, 0.0}, {std::nan("")}, exact); }).find("rho[0]"), std::string::npos);
  EXPECT_NE(message_of([&] { box.bounds({0.05, 0.0}, {}, exact); }).find("rho: give at least one"),
            std::string::npos);
  EXPECT_NE(message_of([&] { box.bounds({0.05, 0.0}, {0.1}, pm::parse_bound_class("fraction:0.0001")); })
                .find("f N >= 1"),
            std::string::npos);
  po::CurveOptions cert;
  cert.certify = true;
  EXPECT_NE(message_of([&] { box.bounds({0.05, 0.0}, {0.2, 0.1}, exact, cert); }).find("strictly increasing"),
            std::string::npos);
}

TEST(OnlineObject, AnEmptyClassGivesNaNAndItsStatus) {
  // CoP in a corner: no distribution with 90% of the object in contact puts it there.
  po::ObjectOptions o;
  o.cop = po::CopChoice::at({0.049, 0.049});
  const po::Object box(rectangle(0.1, 0.1), o);
  const auto b = box.bounds({-0.05, 0.0}, {0.0, 1.0}, pm::parse_bound_class("fraction:0.9"));
  for (size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(b.status[j], ps::BoundStatus::InfeasibleClass);
    EXPECT_TRUE(std::isnan(b.omega_lo[j]) && std::isnan(b.omega_hi[j]));
  }
  EXPECT_FALSE(b.feasible());
}

TEST(OnlineObject, CertifiedCellsContainDenseRandomPointSolves) {
  const pt::RandomCase c = pt::random_case(7, 150);
  po::ObjectOptions o;
  o.grid_spacing = c.grid_spacing;
  o.cop = po::CopChoice::at(c.cop);
  const po::Object object(outline_of(c), o);
  po::CurveOptions cert;
  cert.certify = true;
  for (const char* cls : {"exact", "fraction:0.5"}) {
    const auto bc = pm::parse_bound_class(cls);
    const auto b = object.bounds(c.contact, po::uniform_rho(41), bc, cert);
    ASSERT_TRUE(b.feasible()) << cls;
    ASSERT_TRUE(b.cells.shape_error().empty()) << b.cells.shape_error();
    const pullbounds::CellSet& cells = b.cells;
    const pm::SupportSet set = object.support_set(c.contact, bc);
    ps::FastSolver fast;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (size_t k = 0; k < cells.size(); ++k)
      for (int q = 0; q < 6; ++q) {
        const double r = q == 0   ? cells.rho[k]
                         : q == 1 ? cells.rho[k + 1]
                                  : cells.rho[k] + u(rng) * (cells.rho[k + 1] - cells.rho[k]);
        const auto p = fast.solve(set, r);
        ASSERT_EQ(p.status, ps::BoundStatus::Ok);
        const double up = cells.upper[2 * k] + cells.upper[2 * k + 1] * std::sin(r);
        const double lo = cells.lower[2 * k] + cells.lower[2 * k + 1] * std::sin(r);
        const double slack = 4e-10 * (1.0 + std::abs(up) + std::abs(lo));
        EXPECT_LE(p.omega_hi, up + slack) << cls << " cell " << k << " rho " << r;
        EXPECT_GE(p.omega_lo, lo - slack) << cls << " cell " << k << " rho " << r;
      }
  }
}

TEST(OnlineObject, InMemoryFitsDominateAndThePlannerTakesThem) {
  const po::Object box(rectangle(0.075, 0.05), [] {
    po::ObjectOptions o;
    o.grid_spacing = 0.005;
    return o;
  }());
  po::FitRequest req;
  req.samples = 41;
  req.check_factor = 2;
  const std::vector<Vec2> contacts{{0.0315, 0.019}, {-0.0315, 0.0}};
  const auto cls = pm::parse_bound_class("fraction:0.25");
  const pullbounds::ObjectEntry entry = po::table_entry(box, "box", contacts, {cls}, req);
  ASSERT_EQ(entry.contacts.size(), 2u);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (size_t k = 0; k < contacts.size(); ++k) {
    const pullbounds::BoundCurves& c = entry.contacts[k].classes.at(0);
    ASSERT_TRUE(c.feasible);
    EXPECT_NEAR(c.upper.value(0.0), 0.0, 1e-12);  // the equilibrium is kept
    EXPECT_NEAR(c.lower.value(0.0), 0.0, 1e-12);
    // The Table loader's own proof (its round-off slack, 1e-11 relative to
    // 1 + max |omega|), independent of the fitter's bookkeeping.
    double scale = 1.0;
    for (double v : c.omega_hi) scale = std::max(scale, 1.0 + std::abs(v));
    for (double v : c.omega_lo) scale = std::max(scale, 1.0 + std::abs(v));
    pullbounds::DominationOptions dom;
    dom.slack = 1e-11 * scale;
    EXPECT_TRUE(pullbounds::check_domination(c.upper, pullbounds::BoundSide::Upper, c.cells, dom).ok);
    EXPECT_TRUE(pullbounds::check_domination(c.lower, pullbounds::BoundSide::Lower, c.cells, dom).ok);
    const pm::SupportSet set = box.support_set(contacts[k], cls);
    ps::FastSolver fast;
    for (int q = 0; q < 200; ++q) {
      const double r = angle(rng);
      const auto p = fast.solve(set, r);
      EXPECT_GE(c.upper.value(r), p.omega_hi - 1e-9) << "contact " << k << " rho " << r;
      EXPECT_LE(c.lower.value(r), p.omega_lo + 1e-9) << "contact " << k << " rho " << r;
    }
  }
  const pullbounds::PullPlanner planner(entry, "fraction:0.25");
  pullbounds::PlannerOptions opt;
  opt.steps = 40;
  const pullbounds::Plan plan = planner.plan({0.3, 0.3, 0.0}, {0.5, 0.3, 0.3}, std::nullopt, opt);
  EXPECT_EQ(plan.status, pullbounds::PlanStatus::Planned) << plan.message;
}
