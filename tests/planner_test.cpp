// The planner's parts against independent checks: Dubins words end where they
// should, the box QP meets its KKT conditions, the final cost's derivatives
// match finite differences, DDP reaches a first-order stationary point of the
// true (finite-difference) objective, and the contact choice follows its rule.
#include "geometry/random.h"
#include "pullbounds_internal/box_qp.h"
#include "pullbounds/dubins.h"
#include "pullbounds/planner.h"
#include "pullbounds/pull_ddp.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;

double angle_gap(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

TEST(Dubins, EveryWordEndsAtTheGoalPose) {
  geometry::Random rng(9);
  int words = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Pose2 s{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-4, 4)};
    const Pose2 g{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-4, 4)};
    const double r = rng.uniform(0.05, 0.6);
    const auto all = dubins_candidates(s, g, r);
    ASSERT_GE(all.size(), 4u);  // the four CSC words always exist
    for (const auto& p : all) {
      const Pose2 e = p.at(p.length());
      EXPECT_NEAR(e.x, g.x, 1e-9) << p.word_name();
      EXPECT_NEAR(e.y, g.y, 1e-9) << p.word_name();
      EXPECT_LT(angle_gap(e.heading, g.heading), 1e-9) << p.word_name();
      ++words;
    }
    const auto best = shortest_dubins(s, g, r);
    for (const auto& p : all) EXPECT_LE(best.length(), p.length() + 1e-15);
    // No path of bounded curvature is shorter than the straight distance.
    EXPECT_GE(best.length(), std::hypot(g.x - s.x, g.y - s.y) - 1e-12);
  }
  EXPECT_GT(words, 2000);
}

TEST(Dubins, AlignedPosesGiveTheStraightLine) {
  const auto p = shortest_dubins({0, 0, 0.3}, {std::cos(0.3), std::sin(0.3), 0.3}, 0.2);
  EXPECT_NEAR(p.length(), 1.0, 1e-12);
}

TEST(BoxQp, SolutionsMeetTheKktConditions) {
  geometry::Random rng(4);
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Matrix2d M;
    M << rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1);
    const Eigen::Matrix2d H = M * M.transpose() + 1e-3 * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d g(rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Eigen::Vector2d lo(rng.uniform(-1, 0), trial % 2 ? -INFINITY : rng.uniform(-1, 0));
    const Eigen::Vector2d hi(rng.uniform(0, 1), trial % 3 ? INFINITY : rng.uniform(0, 1));
    const auto r = solve_box_qp<2>(H, g, lo, hi, Eigen::Vector2d::Zero());
    ASSERT_EQ(r.status, BoxQpStatus::Converged);
    const Eigen::Vector2d grad = H * r.x + g;
    for (int i = 0; i < 2; ++i) {
      EXPECT_GE(r.x[i], lo[i] - 1e-15);
      EXPECT_LE(r.x[i], hi[i] + 1e-15);
      const double tol = 1e-9 * (1 + g.norm());
      if (r.x[i] > lo[i] + 1e-12 && r.x[i] < hi[i] - 1e-12) EXPECT_NEAR(grad[i], 0.0, tol) << trial;
      else if (r.x[i] <= lo[i] + 1e-12) EXPECT_GE(grad[i], -tol) << trial;
      else EXPECT_LE(grad[i], tol) << trial;
    }
  }
}

TEST(PullCost, GradientMatchesFiniteDifferencesAndTheMajoriserLiesAbove) {
  geometry::Random rng(12);
  const PullCost c;
  const Eigen::Vector4d target(0.3, 0.2, 1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    PullState X;
    X << rng.uniform(0, 0.6), rng.uniform(0, 0.4), rng.uniform(0, 2), rng.uniform(0, 2), rng.uniform(0, 1);
    PullState g, hx, hm;
    pull_final_cost(X, target, c, &g, &hx);
    pull_final_cost(X, target, c, nullptr, &hm, true);
    for (int j = 0; j < 5; ++j) {
      const double h = 1e-6;
      PullState p = X, m = X;
      p[j] += h;
      m[j] -= h;
      EXPECT_NEAR(g[j], (pull_final_cost(p, target, c) - pull_final_cost(m, target, c)) / (2 * h), 1e-4 * (1 + std::abs(g[j])));
      PullState gp, gm;
      pull_final_cost(p, target, c, &gp);
      pull_final_cost(m, target, c, &gm);
      EXPECT_NEAR(hx[j], (gp[j] - gm[j]) / (2 * h), 1e-3 * (1 + std::abs(hx[j])));
      EXPECT_GE(hm[j], hx[j] - 1e-12);
      // The majorising quadratic at X lies above the cost along coordinate j.
      const double step = rng.uniform(-0.5, 0.5);
      PullState Y = X;
      Y[j] += step;
      const double q = pull_final_cost(X, target, c) + g[j] * step + 0.5 * hm[j] * step * step;
      EXPECT_GE(q, pull_final_cost(Y, target, c) - 1e-9);
    }
  }
}

// Synthetic bounds omega = -k sin(rho) (upper k = 6, lower k = 12).
std::pair<TabulatedCurve, TabulatedCurve> sine_bounds() {
  FourierSeries up, lo;
  up.a = {0, 0};
  up.b = {0, -6};
  lo.a = {0, 0};
  lo.b = {0, -12};
  return {TabulatedCurve(up, TabulatedCurve::Side::Upper), TabulatedCurve(lo, TabulatedCurve::Side::Lower)};
}

double total_cost(const TabulatedCurve& u, const TabulatedCurve& l, const PullState& x0, const Eigen::Vector4d& target,
                  const std::vector<PullControl>& U) {
  PullState X = x0;
  for (const auto& c : U) X = pull_step(u, l, X, c);
  return pull_final_cost(X, target, PullCost{});
}

TEST(PullDdp, ReachesAStationaryPointOfTheTrueObjective) {
  const auto [up, lo] = sine_bounds();
  PullState x0;
  x0 << 0, 0, 1.0, 0.6, 0;  // bounds apart; the pull must bring them together
  const Eigen::Vector4d target(0.15, 0.05, 0.2, 0.2);
  std::vector<PullControl> U(20, PullControl(0.005, 0.2 - M_PI + M_PI));  // heading 0.2
  for (auto& u : U) u[1] = 0.3;
  DdpOptions o;
  o.max_iterations = 500;
  o.tolerance_cost = 1e-12;
  const DdpResult r = solve_pull_ddp(up, lo, x0, target, U, PullCost{}, o);
  EXPECT_LT(r.cost, r.initial_cost);
  ASSERT_EQ(r.U.size(), 20u);
  ASSERT_EQ(r.X.size(), 21u);
  // The returned states are the rollout of the returned controls.
  EXPECT_NEAR(total_cost(up, lo, x0, target, r.U), r.cost, 1e-12 * (1 + r.cost));
  // First-order optimality by central differences: zero gradient on free
  // controls, the right sign on controls at a bound of d.
  const double scale = 1 + r.cost;
  for (size_t i = 0; i < r.U.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      auto p = r.U, m = r.U;
      const double h = 1e-7;
      p[i][j] += h;
      m[i][j] -= h;
      const double g = (total_cost(up, lo, x0, target, p) - total_cost(up, lo, x0, target, m)) / (2 * h);
      EXPECT_GE(r.U[i][0], 0.0);
      EXPECT_LE(r.U[i][0], o.d_max);
      if (j == 0 && r.U[i][0] >= o.d_max - 1e-12) EXPECT_LE(g, 1e-3 * scale) << i;
      else if (j == 0 && r.U[i][0] <= 1e-12) EXPECT_GE(g, -1e-3 * scale) << i;
      else EXPECT_NEAR(g, 0.0, 1e-2 * scale) << i << " " << j << " status " << to_string(r.status);
    }
}

TEST(Planner, NearestBranch) {
  EXPECT_NEAR(nearest_branch(0.1, 6.0), 0.1 + 2 * M_PI, 1e-15);
  EXPECT_NEAR(nearest_branch(0.1, -3.0), 0.1, 1e-15);
  EXPECT_NEAR(nearest_branch(3.0, -3.0), 3.0 - 2 * M_PI, 1e-15);
}

TEST(Planner, PicksTheCheapestContactInsideTheWorkspaceAndReportsNone) {
  const Table t = Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  const PullPlanner planner(t, "acrylic", "fraction_0.25");
  // Pose round trip through a contact.
  const ObjectPose pose{0.3, 0.2, 0.7};
  for (size_t k = 0; k < planner.contacts(); ++k) {
    const ObjectPose back = planner.object_pose(k, planner.contact_position(k, pose), planner.theta_of(k, pose.psi));
    EXPECT_NEAR(back.x, pose.x, 1e-14);
    EXPECT_NEAR(back.y, pose.y, 1e-14);
    EXPECT_NEAR(back.psi, pose.psi, 1e-14);
  }
  PlannerOptions o;
  o.turning_radii = {0.1};
  const ObjectPose start{0.25, 0.25, 0.3}, goal{0.5, 0.35, 1.2};
  const Plan plan = planner.plan(start, goal, Workspace{0.91, 0.61}, o);
  ASSERT_EQ(plan.status, PlanStatus::Planned) << plan.message;
  ASSERT_EQ(plan.candidates.size(), planner.contacts());
  for (const auto& c : plan.candidates)
    if (c.inside_workspace) {
      EXPECT_GE(c.guaranteed_cost, plan.best()->guaranteed_cost);
    }
  const ContactPlan& b = *plan.best();
  // The guarantee is the accurate propagation along the plan, from [theta0, theta0].
  const auto again = BoundPropagator(t.curves("acrylic", static_cast<size_t>(b.contact), "fraction_0.25"))
                         .propagate(planner.contact_position(static_cast<size_t>(b.contact), start),
                                    {b.theta_start, b.theta_start}, b.segments);
  EXPECT_EQ(again.final_bounds().lower, b.guarantee.final_bounds().lower);
  EXPECT_EQ(again.final_bounds().upper, b.guarantee.final_bounds().upper);
  EXPECT_LT(b.ddp.cost, b.ddp.initial_cost);
  // The result does not depend on the number of threads.
  PlannerOptions one = o, three = o;
  one.threads = 1;
  three.threads = 3;
  const Plan p1 = planner.plan(start, goal, Workspace{0.91, 0.61}, one);
  const Plan p3 = planner.plan(start, goal, Workspace{0.91, 0.61}, three);
  ASSERT_EQ(p1.candidates.size(), p3.candidates.size());
  EXPECT_EQ(p1.chosen, p3.chosen);
  for (size_t i = 0; i < p1.candidates.size(); ++i) {
    EXPECT_EQ(p1.candidates[i].guaranteed_cost, p3.candidates[i].guaranteed_cost);
    for (size_t j = 0; j < p1.candidates[i].ddp.U.size(); ++j) EXPECT_EQ(p1.candidates[i].ddp.U[j], p3.candidates[i].ddp.U[j]);
  }
  // Restricted to one contact, plan() gives exactly plan_contact's result.
  PlannerOptions only = o;
  only.contacts = {2};
  const Plan p2 = planner.plan(start, goal, Workspace{0.91, 0.61}, only);
  ASSERT_EQ(p2.candidates.size(), 1u);
  EXPECT_EQ(p2.candidates[0].contact, 2);
  EXPECT_EQ(p2.candidates[0].guaranteed_cost, plan.candidates[2].guaranteed_cost);
  only.contacts = {planner.contacts()};
  EXPECT_THROW(planner.plan(start, goal, Workspace{0.91, 0.61}, only), std::invalid_argument);
  // A workspace the start lies outside of admits no plan: a status, not an error.
  const Plan none = planner.plan(start, goal, Workspace{0.1, 0.1}, o);
  EXPECT_EQ(none.status, PlanStatus::NoPlanInsideWorkspace);
  EXPECT_EQ(none.best(), nullptr);
}

}  // namespace

TEST(Options, DefaultsValidateAndEveryBrokenRuleIsNamed) {
  EXPECT_TRUE(DdpOptions{}.validate().empty());
  EXPECT_TRUE(PropagationOptions{}.validate().empty());
  EXPECT_TRUE(PlannerOptions{}.validate().empty());

  DdpOptions d;
  d.d_max = 0;
  d.mu_factor = 1.0;
  d.trusted_step = 0.05;  // below untrusted_step (0.1)
  d.line_search_steps = 0;
  const auto bd = d.validate();
  ASSERT_EQ(bd.size(), 4u);
  EXPECT_EQ(bd[0], "DdpOptions::d_max = 0: must be in [1e-6, 1] m");
  EXPECT_EQ(bd[1], "DdpOptions::mu_factor = 1: must be in (1, 100]");
  EXPECT_EQ(bd[2], "DdpOptions::line_search_steps = 0: must be in 1..100");
  EXPECT_EQ(bd[3], "DdpOptions::untrusted_step = 0.1: must be in (0, trusted_step]");

  PropagationOptions p;
  p.tolerance = 0.5;
  p.initial_step = -1;
  const auto bp = p.validate();
  ASSERT_EQ(bp.size(), 2u);
  EXPECT_EQ(bp[0], "PropagationOptions::tolerance = 0.5: must be in [1e-14, 1e-2] rad");
  EXPECT_EQ(bp[1], "PropagationOptions::initial_step = -1: must be in (0, 100] m");

  // Nested options are reported under the planner's field names, and the
  // entry points refuse invalid options with every rule in the message.
  PlannerOptions o;
  o.ddp = d;
  o.propagation = p;
  const auto bo = o.validate();
  ASSERT_EQ(bo.size(), 6u);
  EXPECT_EQ(bo[0], "PlannerOptions::ddp.d_max = 0: must be in [1e-6, 1] m");
  EXPECT_EQ(bo[5], "PlannerOptions::propagation.initial_step = -1: must be in (0, 100] m");
  FourierSeries s;
  s.a = {0.0, 0.0};
  s.b = {0.0, -1.0};
  const TabulatedCurve up(s, TabulatedCurve::Side::Upper, 64), lo(s, TabulatedCurve::Side::Lower, 64);
  try {
    solve_pull_ddp(up, lo, PullState::Zero(), Eigen::Vector4d::Zero(), {PullControl(0.01, 0.0)}, PullCost{}, d);
    ADD_FAILURE() << "solve_pull_ddp accepted invalid options";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DdpOptions::d_max = 0: must be in [1e-6, 1] m; DdpOptions::mu_factor"),
              std::string::npos)
        << e.what();
  }
}
