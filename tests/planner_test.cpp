// The planner (pullbounds/planner.h): options' rules, the contact choice and the plans.
#include "geometry/random.h"
#include "pullbounds_internal/box_qp.h"
#include "pullbounds/dubins.h"
#include "pullbounds/planner.h"
#include "pullbounds/pull_ddp.h"

#include "support/option_checks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;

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

TEST(Options, DefaultsValidateAndEveryBrokenRuleIsNamed) {
  EXPECT_TRUE(DdpOptions{}.validate().empty());
  EXPECT_TRUE(PropagationOptions{}.validate().empty());
  EXPECT_TRUE(PlannerOptions{}.validate().empty());

  DdpOptions d;
  d.d_max = 0;
  d.mu_factor = 1.0;
  d.trusted_step = 0.05;  // below untrusted_step (0.1)
  d.line_search_steps = 0;
  using pullbounds::testing::BreaksExactly;
  EXPECT_TRUE(BreaksExactly(d.validate(), {"DdpOptions::d_max = 0: must be in [1e-6, 1] m",
                                           "DdpOptions::mu_factor = 1: must be in (1, 100]",
                                           "DdpOptions::line_search_steps = 0: must be in 1..100",
                                           "DdpOptions::untrusted_step = 0.1: must be in (0, trusted_step]"}));

  PropagationOptions p;
  p.tolerance = 0.5;
  p.initial_step = -1;
  EXPECT_TRUE(BreaksExactly(p.validate(), {"PropagationOptions::tolerance = 0.5: must be in [1e-14, 1e-2] rad",
                                           "PropagationOptions::initial_step = -1: must be in (0, 100] m"}));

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

}  // namespace
