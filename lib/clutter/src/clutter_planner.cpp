#include "pullbounds/clutter_planner.h"
#include "pullbounds/angles.h"

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>

namespace pullbounds::clutter {

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

constexpr double kMetresPerRadian = 0.05;  // how the state metric weighs radians

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& b : v) s += (s.empty() ? "" : "; ") + b;
  return s;
}

// (x, y, l, u) with a metric that weighs the bounds' midpoint and width.
class BoundsSpace : public ob::RealVectorStateSpace {
 public:
  BoundsSpace() : ob::RealVectorStateSpace(4) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    const double* p = a->as<StateType>()->values;
    const double* q = b->as<StateType>()->values;
    const double dx = p[0] - q[0], dy = p[1] - q[1];
    const double dm = 0.5 * ((p[2] + p[3]) - (q[2] + q[3])), dw = (p[3] - p[2]) - (q[3] - q[2]);
    return std::sqrt(dx * dx + dy * dy + kMetresPerRadian * kMetresPerRadian * (dm * dm + dw * dw));
  }
};

struct Context {
  const PullPlanner& planner;
  size_t contact;
  const BoundPropagator& prop;
  const ObjectFootprint& footprint;
  const Scene& scene;
  const ClutterOptions& o;
};

struct Step {
  bool ok = false;
  Segment segment;
  ContactPoint w1;
  OrientationInterval b1;
};

// One step of `step` metres at commanded deviation rho: the certified
// bounds at its end and whether it is valid (see the header).
Step take_step(const Context& c, const ContactPoint& w0, const OrientationInterval& b0, double rho) {
  Step s;
  s.segment = {c.o.step, 0.5 * (b0.lower + b0.upper) + kPi - rho};
  const BoundsAlongPath r = c.prop.propagate(w0, b0, {s.segment}, c.o.planner.propagation);
  s.w1 = {r.nodes[1].x, r.nodes[1].y};
  s.b1 = r.nodes[1].bounds;
  if (c.scene.workspace && !c.scene.workspace->contains(s.w1.x, s.w1.y)) return s;  // the chord is inside iff its ends are
  if (!(s.b1.width() <= c.o.max_width)) return s;
  const double lo = std::min(b0.lower, s.b1.lower), hi = std::max(b0.upper, s.b1.upper);
  s.ok = first_obstacle_touched(c.scene, c.footprint, w0, s.w1, lo, hi, c.o.planner.footprint) < 0;
  return s;
}

// The pre-goal region, sampleable so that SST's goal bias can steer at it:
// samples are the point P with bounds of random width around theta_goal.
class PreGoal : public ob::GoalSampleableRegion {
 public:
  PreGoal(const ob::SpaceInformationPtr& si, ContactPoint p, double theta_goal, double orientation, double radius)
      : ob::GoalSampleableRegion(si), p_(p), theta_(theta_goal), orientation_(orientation) {
    setThreshold(radius);
  }
  double distanceGoal(const ob::State* st) const override {
    const double* v = st->as<ob::RealVectorStateSpace::StateType>()->values;
    const double mid = 0.5 * (v[2] + v[3]);
    const double off = std::abs(std::remainder(mid - theta_, 2 * kPi));
    const double d = std::hypot(v[0] - p_.x, v[1] - p_.y) + kMetresPerRadian * std::max(0.0, off - orientation_);
    // SST asks only of the states it adds to its tree (and the sampled goal
    // states are never asked): a state within the threshold is a solution.
    if (d <= getThreshold()) reached_ = true;
    return d;
  }
  bool reached() const { return reached_; }
  long first_reached() const { return first_; }
  void mark_reached(long iteration) { first_ = iteration; }
  void sampleGoal(ob::State* st) const override {
    double* v = st->as<ob::RealVectorStateSpace::StateType>()->values;
    const double w = rng_.uniformReal(0.0, 0.2), m = theta_ + rng_.uniformReal(-0.5, 0.5) * orientation_;
    v[0] = p_.x, v[1] = p_.y, v[2] = m - 0.5 * w, v[3] = m + 0.5 * w;
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

 private:
  ContactPoint p_;
  double theta_, orientation_;
  mutable ompl::RNG rng_;
  mutable bool reached_ = false;
  long first_ = -1;
};

// One contact's SST search, kept between its turns (plan_in_clutter).
struct Search {
  explicit Search(const Context& context) : c(context) {}
  Context c;
  std::unique_ptr<oc::SimpleSetup> ss;
  std::shared_ptr<PreGoal> pregoal;
  ContactPoint c0, c1, pre;  // contact at the start and the goal; the pre-goal point
  double theta0 = 0, theta_goal = 0;
  long iterations = 0;
  bool done = false;  // reached the goal (and was judged) or used max_iterations
};

// A complete candidate from segments: propagated again from the start and
// judged like every plan of planner.h.
ContactPlan judge(const Context& c, const ObjectPose& start, const ObjectPose& goal, const OrientationInterval& theta0,
                  std::vector<Segment> segments, double approach, int approach_segments) {
  ContactPlan p;
  p.contact = static_cast<int>(c.contact);
  p.theta_start = theta0.lower;
  const ContactPoint c0 = c.planner.contact_position(c.contact, start), c1 = c.planner.contact_position(c.contact, goal);
  p.segments = std::move(segments);
  p.guarantee = c.prop.propagate(c0, theta0, p.segments, c.o.planner.propagation);
  const OrientationInterval end = p.guarantee.final_bounds();
  p.theta_target = nearest_branch(c.planner.theta_of(c.contact, goal.psi), 0.5 * (end.lower + end.upper));
  p.approach_length = approach;
  p.approach_segments = approach_segments;
  p.goal_deviation = std::max(end.upper - p.theta_target, p.theta_target - end.lower);
  const auto& last = p.guarantee.nodes.back();
  p.position_error = std::hypot(last.x - c1.x, last.y - c1.y);
  p.reaches_goal = p.position_error <= c.o.planner.position_tolerance;
  p.meets_tolerance = c.o.planner.goal_tolerance <= 0 || (p.goal_deviation <= c.o.planner.goal_tolerance && p.reaches_goal);
  p.inside_workspace = true;
  if (c.scene.workspace)
    for (const auto& n : p.guarantee.nodes) p.inside_workspace = p.inside_workspace && c.scene.workspace->contains(n.x, n.y);
  p.clearance = check_clearance(c.scene, c.footprint, p.guarantee, c.o.planner.footprint);
  // The first-order rollout (pull_step.h) for the plan's CSV columns, and the cost.
  PullState x;
  x << c0.x, c0.y, theta0.upper, theta0.lower, 0.0;
  p.ddp.X = {x};
  p.ddp.U.clear();
  for (const Segment& s : p.segments) {
    const PullControl u(s.length, s.heading);
    p.ddp.U.push_back(u);
    p.ddp.X.push_back(pull_step(c.prop.upper(), c.prop.lower(), p.ddp.X.back(), u));
  }
  PullState xg = p.ddp.X.back();
  xg[0] = last.x;
  xg[1] = last.y;
  xg[2] = end.upper;
  xg[3] = end.lower;
  const Eigen::Vector4d target(c1.x, c1.y, p.theta_target, p.theta_target);
  p.guaranteed_cost = pull_final_cost(xg, target, c.o.planner.cost);
  p.ddp.cost = pull_final_cost(p.ddp.X.back(), target, c.o.planner.cost);
  p.ddp.initial_cost = p.ddp.cost;
  p.ddp.iterations = 0;
  p.ddp.status = DdpStatus::MaxIterations;
  p.ddp.message = "sampled by SST (no DDP)";
  return p;
}

bool good(const ContactPlan& p) { return p.acceptable() && p.meets_tolerance; }

// The straight chord a -> b appended in pieces of at most `step` (nothing
// when a == b), its heading on the branch nearest `near`.
void append_chord(std::vector<Segment>& segs, const ContactPoint& a, const ContactPoint& b, double step, double near) {
  const double gap = std::hypot(b.x - a.x, b.y - a.y);
  if (!(gap > 0)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(gap / step - 1e-9)));
  const double h = nearest_branch(std::atan2(b.y - a.y, b.x - a.x), near);
  for (int i = 0; i < n; ++i) segs.push_back({gap / n, h});
}

// Shortcuts (ClutterOptions::shortcut_attempts): the contact path between two
// of its nodes i < j, outside the final approach, replaced by the straight
// chord from w_i to w_j in pieces of at most `step`. The nodes after j stay
// where they were (the segments are commanded), the bounds change, so every
// candidate is judged again from the start like any plan; it replaces the
// plan only if it is still good and shorter. Pairs are drawn from a
// generator seeded by options.seed and the contact: deterministic.
ContactPlan shortcut(const Context& c, const ObjectPose& start, const ObjectPose& goal, double theta0, ContactPlan plan,
                     int tail) {
  std::mt19937_64 rng(c.o.seed * 1000003ULL + c.contact);
  for (int attempt = 0; attempt < c.o.shortcut_attempts; ++attempt) {
    const size_t free = plan.segments.size() - std::min(plan.segments.size(), static_cast<size_t>(tail));
    if (free < 3) break;
    // Nodes 0..free: i in [0, free - 2], j in [i + 2, free].
    const size_t i = rng() % (free - 1);
    const size_t j = i + 2 + rng() % (free - i - 1);
    const auto& a = plan.guarantee.nodes[i];
    const auto& b = plan.guarantee.nodes[j];
    // Shorter by more than 1e-9 m, or not tried: the rest of the path is unchanged.
    if (!(std::hypot(b.x - a.x, b.y - a.y) < b.s - a.s - 1e-9)) continue;
    std::vector<Segment> segs(plan.segments.begin(), plan.segments.begin() + static_cast<long>(i));
    append_chord(segs, {a.x, a.y}, {b.x, b.y}, c.o.step, plan.segments[i].heading);
    segs.insert(segs.end(), plan.segments.begin() + static_cast<long>(j), plan.segments.end());
    ContactPlan cand = judge(c, start, goal, {theta0, theta0}, std::move(segs), c.o.approach, tail);
    if (good(cand)) plan = std::move(cand);
  }
  return plan;
}

void seed_once(uint32_t seed) {
  static std::once_flag once;
  std::call_once(once, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
  });
}

}  // namespace

std::vector<std::string> ClutterOptions::validate() const {
  std::vector<std::string> r;
  auto check = [&](bool ok, const char* field, double v, const char* rule) {
    if (!ok) {
      char b[200];
      std::snprintf(b, sizeof b, "ClutterOptions::%s = %.9g: %s", field, v, rule);
      r.push_back(b);
    }
  };
  check(step >= 1e-4 && step <= planner.ddp.d_max, "step", step, "must be in [1e-4, planner.ddp.d_max] m");
  check(max_rho > 0 && max_rho <= kPi, "max_rho", max_rho, "must be in (0, pi] rad");
  check(max_steps >= 1 && max_steps <= 1000, "max_steps", max_steps, "must be in 1..1000");
  check(max_width > 0 && max_width <= 2 * kPi, "max_width", max_width, "must be in (0, 2 pi] rad");
  check(approach >= 0 && approach <= 10, "approach", approach, "must be in [0, 10] m");
  check(goal_radius > 0 && goal_radius <= 1, "goal_radius", goal_radius, "must be in (0, 1] m");
  check(goal_orientation > 0 && goal_orientation <= kPi, "goal_orientation", goal_orientation, "must be in (0, pi] rad");
  check(goal_bias >= 0 && goal_bias <= 1, "goal_bias", goal_bias, "must be in [0, 1]");
  check(selection_radius > 0 && selection_radius <= 10, "selection_radius", selection_radius, "must be in (0, 10]");
  check(pruning_radius > 0 && pruning_radius <= selection_radius, "pruning_radius", pruning_radius,
        "must be in (0, selection_radius]");
  check(max_iterations >= 1 && max_iterations <= 100000000, "max_iterations", static_cast<double>(max_iterations),
        "must be in 1..1e8");
  check(iterations_after_solution >= 0 && iterations_after_solution <= 100000000, "iterations_after_solution",
        static_cast<double>(iterations_after_solution), "must be in 0..1e8");
  check(slice_iterations >= 1 && slice_iterations <= 100000000, "slice_iterations",
        static_cast<double>(slice_iterations), "must be in 1..1e8");
  check(shortcut_attempts >= 0 && shortcut_attempts <= 100000, "shortcut_attempts", shortcut_attempts,
        "must be in 0..100000");
  check(time_limit > 0 && time_limit <= 86400, "time_limit", time_limit, "must be in (0, 86400] s");
  check(max_contacts >= 1 && max_contacts <= 100000, "max_contacts", max_contacts, "must be in 1..100000");
  for (const std::string& b : planner.validate()) r.push_back("ClutterOptions::planner." + b.substr(b.find("::") + 2));
  return r;
}

Plan ClutterResult::as_plan() const {
  Plan p;
  p.status = status;
  p.message = message;
  p.milliseconds = milliseconds;
  if (has_plan) {
    p.candidates = {plan};
    p.chosen = 0;
  }
  return p;
}

ClutterResult plan_in_clutter(const PullPlanner& planner, const ObjectPose& start, const ObjectPose& goal,
                              const Scene& scene, const ClutterOptions& o) {
  if (const auto broken = o.validate(); !broken.empty()) throw std::invalid_argument(joined(broken));
  // The scene is checked by planner.plan() below, before anything uses it.
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ClutterResult res;
  // 1. The route of planner.h.
  const Plan direct = planner.plan(start, goal, scene, o.planner);
  if (direct.status == PlanStatus::Planned || direct.status == PlanStatus::NoFeasibleContact ||
      (direct.status == PlanStatus::NoPlanInsideWorkspace && direct.candidates.empty())) {
    res.status = direct.status;
    res.message = direct.message;
    if (direct.best()) {
      res.plan = *direct.best();
      res.has_plan = true;
      res.method = "ddp";
    }
    res.milliseconds = 1000 * elapsed();
    return res;
  }
  if (scene.workspace && (!scene.workspace->contains(start.x, start.y) || !scene.workspace->contains(goal.x, goal.y))) {
    res.status = direct.status;
    res.message = direct.message;
    res.milliseconds = 1000 * elapsed();
    return res;
  }
  // 2. SST per contact (one search each, taking turns below), the contacts
  // whose direct plans were cheapest first.
  std::vector<const ContactPlan*> order;
  for (const ContactPlan& c : direct.candidates) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(),
                   [](const ContactPlan* a, const ContactPlan* b) { return a->guaranteed_cost < b->guaranteed_cost; });
  if (order.size() > static_cast<size_t>(o.max_contacts)) order.resize(static_cast<size_t>(o.max_contacts));
  seed_once(o.seed);
  ContactPlan best;
  bool have = false;
  std::vector<std::unique_ptr<Search>> searches;
  for (const ContactPlan* cand : order) {
    const size_t k = static_cast<size_t>(cand->contact);
    const ContactPoint c0 = planner.contact_position(k, start), c1 = planner.contact_position(k, goal);
    const double theta0 = planner.theta_of(k, start.psi);
    const double theta_goal = nearest_branch(planner.theta_of(k, goal.psi), theta0);
    const double phi_goal = theta_goal + kPi;
    const ContactPoint pre{c1.x - o.approach * std::cos(phi_goal), c1.y - o.approach * std::sin(phi_goal)};
    if (scene.workspace && !scene.workspace->contains(pre.x, pre.y)) continue;
    auto search = std::make_unique<Search>(Context{planner, k, *planner.propagator(k), planner.footprint(k), scene, o});
    const Context& c = search->c;

    auto space = std::make_shared<BoundsSpace>();
    ob::RealVectorBounds bounds(4);
    double x0 = std::min({c0.x, c1.x, pre.x}) - 1, x1 = std::max({c0.x, c1.x, pre.x}) + 1;
    double y0 = std::min({c0.y, c1.y, pre.y}) - 1, y1 = std::max({c0.y, c1.y, pre.y}) + 1;
    if (scene.workspace) x0 = 0, y0 = 0, x1 = scene.workspace->width, y1 = scene.workspace->height;
    bounds.setLow(0, x0), bounds.setHigh(0, x1), bounds.setLow(1, y0), bounds.setHigh(1, y1);
    for (int j = 2; j < 4; ++j) bounds.setLow(j, theta0 - 6 * kPi), bounds.setHigh(j, theta0 + 6 * kPi);
    space->setBounds(bounds);
    auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 1);
    ob::RealVectorBounds cb(1);
    cb.setLow(-o.max_rho);
    cb.setHigh(o.max_rho);
    controls->setBounds(cb);
    search->ss = std::make_unique<oc::SimpleSetup>(controls);
    oc::SimpleSetup& ss = *search->ss;
    const oc::SpaceInformationPtr si = ss.getSpaceInformation();
    // A raw pointer: the space information owns this checker.
    ss.setStateValidityChecker([info = si.get()](const ob::State* st) {
      const double* v = st->as<ob::RealVectorStateSpace::StateType>()->values;
      return std::isfinite(v[0]) && info->satisfiesBounds(st);
    });
    ss.setStatePropagator([&c](const ob::State* from, const oc::Control* u, double duration, ob::State* to) {
      const double* v = from->as<ob::RealVectorStateSpace::StateType>()->values;
      const double rho = u->as<oc::RealVectorControlSpace::ControlType>()->values[0];
      ContactPoint w{v[0], v[1]};
      OrientationInterval b{v[2], v[3]};
      double* out = to->as<ob::RealVectorStateSpace::StateType>()->values;
      const long n = std::max(1L, std::lround(duration));
      for (long i = 0; i < n; ++i) {
        const Step s = take_step(c, w, b, rho);
        if (!s.ok) {
          out[0] = std::numeric_limits<double>::quiet_NaN();
          out[1] = out[2] = out[3] = 0;
          return;
        }
        w = s.w1;
        b = s.b1;
      }
      out[0] = w.x, out[1] = w.y, out[2] = b.lower, out[3] = b.upper;
    });
    si->setPropagationStepSize(1.0);
    si->setMinMaxControlDuration(1, static_cast<unsigned>(o.max_steps));
    ob::ScopedState<> s0(space);
    s0[0] = c0.x, s0[1] = c0.y, s0[2] = theta0, s0[3] = theta0;
    ss.setStartState(s0);
    const auto pregoal = std::make_shared<PreGoal>(si, pre, theta_goal, o.goal_orientation, o.goal_radius);
    ss.setGoal(pregoal);
    auto sst = std::make_shared<oc::SST>(si);
    sst->setGoalBias(o.goal_bias);
    sst->setSelectionRadius(o.selection_radius);
    sst->setPruningRadius(o.pruning_radius);
    ss.setPlanner(sst);
    ss.setup();
    search->c0 = c0, search->c1 = c1, search->pre = pre;
    search->theta0 = theta0, search->theta_goal = theta_goal;
    search->pregoal = pregoal;
    searches.push_back(std::move(search));
  }
  // The found path of a search that reached the goal: replayed, completed,
  // judged, refined; kept in `best` if better. True when `best` is good.
  auto finish = [&](Search& sr) {
    const Context& c = sr.c;
    oc::SimpleSetup& ss = *sr.ss;
    const oc::SpaceInformationPtr si = ss.getSpaceInformation();
    const ContactPoint c0 = sr.c0, c1 = sr.c1, pre = sr.pre;
    const double theta0 = sr.theta0, theta_goal = sr.theta_goal;
    // Replay the controls (the same steps), connect to the pre-goal point, approach.
    const oc::PathControl& path = ss.getSolutionPath();
    std::vector<Segment> segs;
    ContactPoint w = c0;
    OrientationInterval b{theta0, theta0};
    bool replayed = true;
    for (size_t i = 0; i < path.getControlCount() && replayed; ++i) {
      const double rho = path.getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values[0];
      const long n = std::max(1L, std::lround(path.getControlDuration(i) / si->getPropagationStepSize()));
      for (long j = 0; j < n; ++j) {
        const Step s = take_step(c, w, b, rho);
        if (!s.ok) replayed = false;
        segs.push_back(s.segment);
        w = s.w1;
        b = s.b1;
      }
    }
    if (!replayed) return false;
    const double phi_in = nearest_branch(theta_goal, 0.5 * (b.lower + b.upper)) + kPi;
    append_chord(segs, w, pre, o.step, phi_in);
    const int tail = o.approach > 0 ? static_cast<int>(std::ceil(o.approach / o.step - 1e-9)) : 0;
    for (int i = 0; i < tail; ++i) segs.push_back({o.approach / tail, phi_in});
    ContactPlan found = judge(c, start, goal, {theta0, theta0}, segs, o.approach, tail);
    if (good(found)) found = shortcut(c, start, goal, theta0, std::move(found), tail);
    // DDP refinement from the found controls; kept only if acceptable and cheaper.
    std::vector<PullControl> init;
    for (const Segment& s : found.segments) init.emplace_back(std::min(s.length, o.planner.ddp.d_max), s.heading);
    PullState x0s;
    x0s << c0.x, c0.y, theta0, theta0, 0.0;
    const Eigen::Vector4d target(c1.x, c1.y, found.theta_target, found.theta_target);
    const DdpResult refined = solve_pull_ddp(c.prop.upper(), c.prop.lower(), x0s, target, init, o.planner.cost, o.planner.ddp);
    std::string method = "sst";
    if (refined.usable()) {
      std::vector<Segment> rs;
      for (const auto& u : refined.U) rs.push_back({u[0], u[1]});
      ContactPlan r = judge(c, start, goal, {theta0, theta0}, rs, o.approach, tail);
      if (good(r) && (!good(found) || r.guaranteed_cost < found.guaranteed_cost)) {
        r.ddp.status = refined.status;
        r.ddp.iterations = refined.iterations;
        r.ddp.message = "DDP from the SST path";
        found = std::move(r);
        method = "sst+ddp";
      }
    }
    found.milliseconds = 1000 * elapsed();
    const bool better = !have || (good(found) && !good(best)) ||
                        (found.acceptable() && !best.acceptable()) ||
                        (good(found) == good(best) && found.acceptable() == best.acceptable() &&
                         found.guaranteed_cost < best.guaranteed_cost);
    if (better) {
      best = std::move(found);
      res.method = method;
      have = true;
    }
    return good(best);
  };
  // SST on the contacts in turn, slice_iterations each, until a plan is good,
  // every search has used max_iterations, or the time limit. A search that
  // reaches the goal goes on iterations_after_solution iterations (SST keeps
  // improving until told to stop) and is then judged.
  for (bool more = true; more;) {
    more = false;
    for (const auto& sp : searches) {
      Search& sr = *sp;
      if (sr.done || elapsed() > o.time_limit) continue;
      more = true;
      const long until = std::min(o.max_iterations, sr.iterations + o.slice_iterations);
      PreGoal& pg = *sr.pregoal;
      const ob::PlannerTerminationCondition ptc([&] {
        ++sr.iterations;
        if (pg.first_reached() < 0 && pg.reached()) pg.mark_reached(sr.iterations);
        if (elapsed() > o.time_limit) return true;
        return pg.first_reached() < 0 ? sr.iterations >= until
                                       : sr.iterations > pg.first_reached() + o.iterations_after_solution;
      });
      const ob::PlannerStatus status = sr.ss->solve(ptc);
      if (pg.first_reached() >= 0 || sr.iterations >= o.max_iterations) sr.done = true;
      if (status != ob::PlannerStatus::EXACT_SOLUTION || pg.first_reached() < 0) continue;
      if (finish(sr)) {
        more = false;
        break;
      }
    }
  }
  for (const auto& sp : searches) res.iterations += sp->iterations;
  res.milliseconds = 1000 * elapsed();
  if (have && best.acceptable()) {
    res.plan = std::move(best);
    res.has_plan = true;
    res.status = good(res.plan) ? PlanStatus::Planned : PlanStatus::CannotGuarantee;
    char b[200];
    std::snprintf(b, sizeof b, "contact %d, %s, %ld SST iterations", res.plan.contact, res.method.c_str(), res.iterations);
    res.message = b;
    if (!good(res.plan)) {
      std::snprintf(b, sizeof b, "; guarantees %.4g deg, not %.4g deg", res.plan.goal_deviation * 180 / kPi,
                    o.planner.goal_tolerance * 180 / kPi);
      res.message += b;
    }
  } else {
    res.status = PlanStatus::Blocked;
    res.method.clear();
    res.message = "no path proven clear of the obstacles was found (" + std::to_string(res.iterations) +
                  " SST iterations over " + std::to_string(order.size()) + " contacts)";
    if (direct.best()) res.message += "; direct route: " + direct.message;
  }
  return res;
}

}  // namespace pullbounds::clutter
