// The planner's goal tolerance and obstacles (pullbounds/planner.h): what a
// plan claims is checked by executing it in the true-motion simulator with
// random and adversarial (extreme) distributions of the class, and by
// placing the exact outline along the simulated motion.
#include "geometry/random.h"
#include "pullbounds/angles.h"
#include "pullbounds/planner.h"
#include "simulate/table_contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;

const char* kClass = "fraction_0.25";

Table acrylic() { return Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5"); }

// Every simulated motion of the plan: random and extreme distributions.
std::vector<std::vector<simulate::TrueMotion::Node>> executions(const PullPlanner& planner, const ContactPlan& b,
                                                                 const ObjectPose& start, int count) {
  const size_t k = static_cast<size_t>(b.contact);
  const simulate::TableContact sim(planner.object(), k, kClass);
  std::vector<std::vector<simulate::TrueMotion::Node>> out;
  for (int i = 0; i < count; ++i) {
    const std::string spec = (i % 2 ? "extreme:" : "random:") + std::to_string(i);
    const simulate::TrueMotion motion = sim.motion(simulate::DistributionSpec::parse(spec));
    out.push_back(motion.simulate(planner.contact_position(k, start), b.theta_start, b.segments, 1e-10));
  }
  return out;
}

TEST(PlannerGoal, ToleranceIsProvenAndHoldsInSimulation) {
  const Table t = acrylic();
  const PullPlanner planner(t, "acrylic", kClass);
  geometry::Random rng(5);
  int planned = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const ObjectPose start{rng.uniform(0.2, 0.7), rng.uniform(0.2, 0.4), rng.uniform(-kPi, kPi)};
    const ObjectPose goal{start.x + rng.uniform(-0.2, 0.2), start.y + rng.uniform(-0.1, 0.1), rng.uniform(-kPi, kPi)};
    PlannerOptions o;
    o.goal_tolerance = 1.0 * kPi / 180.0;
    const Plan plan = planner.plan(start, goal, Workspace{0.91, 0.61}, o);
    if (plan.status != PlanStatus::Planned) {
      EXPECT_EQ(plan.status, PlanStatus::CannotGuarantee) << plan.message;
      continue;
    }
    ++planned;
    const ContactPlan& b = *plan.best();
    EXPECT_LE(b.goal_deviation, o.goal_tolerance);
    EXPECT_LE(b.position_error, o.position_tolerance);
    // Independently: the end of every simulated motion is within the tolerance.
    for (const auto& run : executions(planner, b, start, 6)) {
      const double err = run.back().theta - b.theta_target;
      EXPECT_LE(std::abs(err), o.goal_tolerance + 1e-9) << "trial " << trial;
      EXPECT_LE(std::hypot(run.back().x - planner.contact_position(static_cast<size_t>(b.contact), goal).x,
                           run.back().y - planner.contact_position(static_cast<size_t>(b.contact), goal).y),
                o.position_tolerance + 1e-12);
    }
  }
  EXPECT_GE(planned, 3);
  // A tolerance no plan can prove is a status with the best deviation found.
  PlannerOptions tight;
  tight.goal_tolerance = 1e-9;
  tight.turning_radii = {0.1};
  tight.approach_lengths = {0.05};
  const Plan none = planner.plan({0.3, 0.3, 0.0}, {0.5, 0.35, 1.0}, Workspace{0.91, 0.61}, tight);
  EXPECT_EQ(none.status, PlanStatus::CannotGuarantee);
  ASSERT_NE(none.best(), nullptr);
  EXPECT_GT(none.best()->goal_deviation, tight.goal_tolerance);
  EXPECT_NE(none.message.find("guarantees"), std::string::npos) << none.message;
}

// Points of the placed outline inside an obstacle (even-odd), sampled along
// the simulated motion: what "clear" must rule out.
bool outline_meets(const PullPlanner& planner, size_t k, const Polygon2& q,
                   const std::vector<simulate::TrueMotion::Node>& run) {
  auto inside = [&](const Point2& p) {
    bool in = false;
    for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
      if ((q[i].y > p.y) != (q[j].y > p.y) && p.x < q[j].x + (p.y - q[j].y) * (q[i].x - q[j].x) / (q[i].y - q[j].y))
        in = !in;
    return in;
  };
  for (const auto& n : run)
    for (const Polygon2& poly : planner.footprint(k).placed({n.x, n.y}, n.theta))
      for (size_t i = 0; i < poly.size(); ++i)
        for (double f : {0.0, 0.25, 0.5, 0.75}) {
          const Point2& a = poly[i];
          const Point2& b = poly[(i + 1) % poly.size()];
          if (inside({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)})) return true;
        }
  return false;
}

TEST(PlannerGoal, ObstaclesAreAvoidedOrTheStatusSaysBlocked) {
  const Table t = acrylic();
  const PullPlanner planner(t, "acrylic", kClass);
  const ObjectPose start{0.25, 0.3, 0.0}, goal{0.65, 0.3, 0.0};
  PlannerOptions o;
  o.turning_radii = {0.1};
  // Free: the plan's every segment is clear of a far obstacle.
  Scene far;
  far.workspace = Workspace{0.91, 0.61};
  far.finger_radius = 0.005;
  far.obstacles = {{{0.85, 0.55}, {0.9, 0.55}, {0.9, 0.6}}};
  const Plan free = planner.plan(start, goal, far, o);
  ASSERT_EQ(free.status, PlanStatus::Planned) << free.message;
  EXPECT_TRUE(free.best()->clearance.clear);
  // An obstacle on the way: the plans through it are not clear, and whatever
  // is chosen is clear in every simulated motion.
  Scene wall = far;
  wall.obstacles = {{{0.44, 0.0}, {0.46, 0.0}, {0.46, 0.45}, {0.44, 0.45}}};
  const Plan p = planner.plan(start, goal, wall, o);
  int blocked = 0;
  for (const ContactPlan& c : p.candidates) blocked += c.inside_workspace && !c.clearance.clear;
  EXPECT_GT(blocked, 0);
  if (p.status == PlanStatus::Planned) {
    const ContactPlan& b = *p.best();
    EXPECT_TRUE(b.clearance.clear);
    for (const auto& run : executions(planner, b, start, 6))
      EXPECT_FALSE(outline_meets(planner, static_cast<size_t>(b.contact), wall.obstacles[0], run));
  } else {
    EXPECT_EQ(p.status, PlanStatus::Blocked) << p.message;
  }
  // An obstacle over the goal blocks every plan.
  Scene over = far;
  over.obstacles = {{{0.6, 0.25}, {0.7, 0.25}, {0.7, 0.35}, {0.6, 0.35}}};
  const Plan q = planner.plan(start, goal, over, o);
  EXPECT_EQ(q.status, PlanStatus::Blocked);
  EXPECT_STREQ(to_string(q.status), "no_collision_free_plan");
  EXPECT_NE(q.message.find("may touch obstacle 0"), std::string::npos) << q.message;
  // An invalid scene is refused with its rule.
  Scene bad = far;
  bad.finger_radius = -1;
  EXPECT_THROW(planner.plan(start, goal, bad, o), std::invalid_argument);
}

}  // namespace
