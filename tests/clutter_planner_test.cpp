// The planner among obstacles (pullbounds/clutter_planner.h): a wall that
// blocks the direct route is planned around, the plan is proven clear and
// the proof holds in the true-motion simulator (random and extreme
// distributions, every simulated pose tested against the exact outline).
#include "pullbounds/angles.h"
#include "pullbounds/clutter_planner.h"
#include "simulate/table_contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;

bool inside(const Point2& p, const Polygon2& q) {
  bool in = false;
  for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
    if ((q[i].y > p.y) != (q[j].y > p.y) && p.x < q[j].x + (p.y - q[j].y) * (q[i].x - q[j].x) / (q[i].y - q[j].y))
      in = !in;
  return in;
}

TEST(ClutterPlanner, GoesAroundAWallAndStaysClearInSimulation) {
  const Table t = Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  const PullPlanner planner(t, "acrylic", "fraction_0.25");
  Scene scene;
  scene.workspace = Workspace{0.91, 0.61};
  scene.finger_radius = 0.005;
  const Polygon2 wall{{0.44, 0.0}, {0.47, 0.0}, {0.47, 0.42}, {0.44, 0.42}};
  scene.obstacles = {wall};
  const ObjectPose start{0.25, 0.2, 0.0}, goal{0.7, 0.2, 0.0};
  // The direct route is blocked (the precondition of this test).
  ASSERT_EQ(planner.plan(start, goal, scene).status, PlanStatus::Blocked);
  const clutter::ClutterResult r = clutter::plan_in_clutter(planner, start, goal, scene);
  ASSERT_EQ(r.status, PlanStatus::Planned) << r.message;
  ASSERT_TRUE(r.has_plan);
  EXPECT_NE(r.method, "ddp");
  const ContactPlan& b = r.plan;
  EXPECT_TRUE(b.clearance.clear);
  EXPECT_LE(b.position_error, 0.005);
  // The guarantee is the propagation of the plan's own segments from the start.
  const size_t k = static_cast<size_t>(b.contact);
  const auto again = planner.propagator(k)->propagate(planner.contact_position(k, start), {b.theta_start, b.theta_start},
                                                      b.segments);
  EXPECT_EQ(again.final_bounds().upper, b.guarantee.final_bounds().upper);
  EXPECT_TRUE(check_clearance(scene, planner.footprint(k), again).clear);
  // The contact path goes over the wall's end (y > 0.42) somewhere.
  double top = 0;
  for (const auto& n : b.guarantee.nodes) top = std::max(top, n.y);
  EXPECT_GT(top, 0.42);
  // Simulated motions: every pose (each segment in 4 pieces) clear of the wall, inside the bounds.
  const simulate::TableContact sim(planner.object(), k, "fraction_0.25");
  std::vector<Segment> fine;
  for (const Segment& s : b.segments)
    for (int q = 0; q < 4; ++q) fine.push_back({s.length / 4, s.heading});
  for (int e = 0; e < 4; ++e) {
    const std::string spec = (e % 2 ? "extreme:" : "random:") + std::to_string(e);
    const simulate::TrueMotion motion = sim.motion(simulate::DistributionSpec::parse(spec));
    const auto truth = motion.simulate(planner.contact_position(k, start), b.theta_start, fine, 1e-9);
    for (size_t j = 0; j < truth.size(); ++j) {
      const auto& n = truth[j];
      for (const Polygon2& poly : planner.footprint(k).placed({n.x, n.y}, n.theta))
        for (const Point2& v : poly) ASSERT_FALSE(inside(v, wall)) << spec << " node " << j;
      for (const Point2& v : wall)
        for (const Polygon2& poly : planner.footprint(k).placed({n.x, n.y}, n.theta)) ASSERT_FALSE(inside(v, poly));
      if (j % 4 == 0) {
        const auto& g = b.guarantee.nodes[j / 4].bounds;
        EXPECT_GE(n.theta, g.lower - 1e-6);
        EXPECT_LE(n.theta, g.upper + 1e-6);
      }
    }
  }
}

TEST(ClutterPlanner, OptionsAreValidated) {
  clutter::ClutterOptions o;
  o.max_rho = 0;
  o.pruning_radius = 1;
  o.shortcut_attempts = -1;
  o.planner.steps = 0;
  const auto broken = o.validate();
  ASSERT_EQ(broken.size(), 4u);
  EXPECT_EQ(broken[0], "ClutterOptions::max_rho = 0: must be in (0, pi] rad");
  EXPECT_NE(broken[1].find("ClutterOptions::pruning_radius"), std::string::npos);
  EXPECT_EQ(broken[2], "ClutterOptions::shortcut_attempts = -1: must be in 0..100000");
  EXPECT_NE(broken[3].find("ClutterOptions::planner.steps = 0"), std::string::npos) << broken[3];
}

}  // namespace
