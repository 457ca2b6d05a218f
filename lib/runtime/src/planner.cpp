#include "pullbounds/planner.h"
#include "pullbounds/angles.h"

#include "pullbounds_internal/option_rules.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <thread>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace pullbounds {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Planned: return "planned";
    case PlanStatus::NoPlanInsideWorkspace: return "no_plan_inside_workspace";
    case PlanStatus::NoFeasibleContact: return "no_feasible_contact";
    case PlanStatus::Blocked: return "no_collision_free_plan";
    case PlanStatus::CannotGuarantee: return "cannot_guarantee";
  }
  return "?";
}

namespace {
void throw_if_invalid(const PlannerOptions& o) {
  if (const std::vector<std::string> broken = o.validate(); !broken.empty())
    throw std::invalid_argument(options::joined(broken));
}
}  // namespace

std::vector<std::string> PlannerOptions::validate() const {
  options::Rules r("PlannerOptions");
  r.check(steps >= 1 && steps <= 100000, "steps", steps, "must be in 1..100000");
  r.check(threads >= 0 && threads <= 1024, "threads", threads, "must be in 0..1024 (0: all cores)");
  for (int j = 0; j < 4; ++j) {
    r.check(cost.weights[j] >= 0.0 && cost.weights[j] <= 1e9, "cost.weights[" + std::to_string(j) + "]",
            cost.weights[j], "must be in [0, 1e9]");
    r.check(cost.delta[j] >= 1e-9 && cost.delta[j] <= 1e3, "cost.delta[" + std::to_string(j) + "]", cost.delta[j],
            "must be in [1e-9, 1e3] (m, m, rad, rad)");
  }
  r.check(cost.lambda >= 0.0 && cost.lambda <= 1e9, "cost.lambda", cost.lambda, "must be in [0, 1e9] 1/m^2");
  r.check(!turning_radii.empty() && turning_radii.size() <= kMaxTurningRadii, "turning_radii",
          std::to_string(turning_radii.size()) + " radii", "give 1.." + std::to_string(kMaxTurningRadii) + " radii");
  for (size_t j = 0; j < turning_radii.size(); ++j)
    r.check(turning_radii[j] >= 1e-4 && turning_radii[j] <= 100.0, "turning_radii[" + std::to_string(j) + "]",
            turning_radii[j], "must be in [1e-4, 100] m");
  r.check(goal_tolerance >= 0.0 && goal_tolerance <= kPi, "goal_tolerance", goal_tolerance,
          "must be in [0, pi] rad (0: none)");
  r.check(position_tolerance > 0.0 && position_tolerance <= 10.0, "position_tolerance", position_tolerance,
          "must be in (0, 10] m");
  r.check(approach_lengths.size() <= kMaxApproachLengths, "approach_lengths",
          std::to_string(approach_lengths.size()) + " lengths", "give at most " + std::to_string(kMaxApproachLengths));
  for (size_t j = 0; j < approach_lengths.size() && j < kMaxApproachLengths; ++j)
    r.check(approach_lengths[j] > 0.0 && approach_lengths[j] <= 10.0, "approach_lengths[" + std::to_string(j) + "]",
            approach_lengths[j], "must be in (0, 10] m");
  r.nest("ddp", ddp.validate());
  r.nest("footprint", footprint.validate());
  r.nest("propagation", propagation.validate());
  return r.take();
}

double nearest_branch(double theta, double reference) {
  return theta + 2.0 * kPi * std::round((reference - theta) / (2.0 * kPi));
}

PullPlanner::PullPlanner(const Table& table, const std::string& object, const std::string& class_key)
    : PullPlanner(table.object(object), class_key) {}

PullPlanner::PullPlanner(ObjectEntry object, const std::string& class_key)
    : object_(std::make_shared<const ObjectEntry>(std::move(object))) {
  const std::string key = class_key_of(class_key);
  for (size_t k = 0; k < object_->contacts.size(); ++k) {
    const ContactEntry& e = object_->contacts[k];
    const BoundCurves* c = nullptr;
    for (const BoundCurves& b : e.classes)
      if (b.class_key == key) c = &b;
    if (!c) {
      std::string have;
      for (const BoundCurves& b : e.classes) have += (have.empty() ? "" : ", ") + b.class_key;
      throw TableError("object '" + object_->name + "' contact " + std::to_string(k) + ": no class '" + key +
                       "' (have: " + have + ")");
    }
    if (c->feasible) propagators_.emplace_back(std::in_place, *c);
    else propagators_.emplace_back(std::nullopt);
    cop_angle_.push_back(std::atan2(e.cop.y - e.contact.y, e.cop.x - e.contact.x));
    if (!object_->outline.empty()) footprints_.emplace_back(std::in_place, object_->outline, e.contact, e.cop);
    else footprints_.emplace_back(std::nullopt);
  }
}

const ObjectFootprint& PullPlanner::footprint(size_t k) const {
  if (!footprints_.at(k))
    throw std::invalid_argument("object '" + object_->name + "' has no outline: obstacles cannot be checked");
  return *footprints_[k];
}

double PullPlanner::theta_of(size_t k, double psi) const { return psi + cop_angle_.at(k); }

ContactPoint PullPlanner::contact_position(size_t k, const ObjectPose& p) const {
  const Point2& c = object_->contacts.at(k).contact;
  const double cs = std::cos(p.psi), sn = std::sin(p.psi);
  return {p.x + cs * c.x - sn * c.y, p.y + sn * c.x + cs * c.y};
}

ObjectPose PullPlanner::object_pose(size_t k, const ContactPoint& w, double theta) const {
  const Point2& c = object_->contacts.at(k).contact;
  const double psi = theta - cop_angle_.at(k);
  const double cs = std::cos(psi), sn = std::sin(psi);
  return {w.x - (cs * c.x - sn * c.y), w.y - (sn * c.x + cs * c.y), psi};
}

namespace {

// N chords of equal arc length along the Dubins path; headings unwrapped
// continuously from the start heading.
std::vector<PullControl> resample(const DubinsPath& path, int n, double d_max) {
  std::vector<PullControl> u;
  const double L = path.length();
  Pose2 prev = path.at(0.0);
  double heading = path.start.heading;
  for (int i = 1; i <= n; ++i) {
    const Pose2 p = path.at(L * i / n);
    const double dx = p.x - prev.x, dy = p.y - prev.y;
    const double d = std::hypot(dx, dy);
    if (d > 1e-12) heading = nearest_branch(std::atan2(dy, dx), heading);
    u.emplace_back(std::min(d, d_max), heading);
    prev = p;
  }
  return u;
}

}  // namespace

ContactPlan PullPlanner::plan_contact(size_t k, const ObjectPose& start, const ObjectPose& goal,
                                      const std::optional<Workspace>& ws, const PlannerOptions& o) const {
  Scene scene;
  scene.workspace = ws;
  return plan_contact(k, start, goal, scene, o);
}

namespace {

// How candidate plans are ordered: acceptable first (inside the workspace,
// clear of the obstacles); then, with a tolerance, those meeting it by cost
// and those missing it by deviation; without one, by cost.
bool better_plan(const ContactPlan& a, const ContactPlan& b, bool with_tolerance) {
  if (a.acceptable() != b.acceptable()) return a.acceptable();
  if (a.inside_workspace != b.inside_workspace) return a.inside_workspace;
  if (with_tolerance) {
    if (a.meets_tolerance != b.meets_tolerance) return a.meets_tolerance;
    if (!a.meets_tolerance) return a.goal_deviation < b.goal_deviation;
  }
  return a.guaranteed_cost < b.guaranteed_cost;
}

}  // namespace

ContactPlan PullPlanner::plan_contact(size_t k, const ObjectPose& start, const ObjectPose& goal, const Scene& scene,
                                      const PlannerOptions& o, const std::optional<OrientationInterval>& start_theta) const {
  if (k >= propagators_.size())
    throw std::invalid_argument("contact " + std::to_string(k) + " out of range (" + std::to_string(propagators_.size()) +
                                " contacts)");
  if (!propagators_[k]) throw EmptyClassError("contact " + std::to_string(k) + ": the class is empty there");
  throw_if_invalid(o);
  if (const std::vector<std::string> broken = scene.validate(); !broken.empty())
    throw std::invalid_argument(options::joined(broken));
  if (start_theta && !(std::isfinite(start_theta->lower) && std::isfinite(start_theta->upper) &&
                       start_theta->lower <= start_theta->upper && std::abs(start_theta->lower) <= 1e4 &&
                       std::abs(start_theta->upper) <= 1e4))
    throw std::invalid_argument("plan_contact: start_theta needs finite lower <= upper within 1e4 rad");
  return plan_valid_contact(k, start, goal, scene, o, start_theta);
}

ContactPlan PullPlanner::plan_valid_contact(size_t k, const ObjectPose& start, const ObjectPose& goal,
                                            const Scene& scene, const PlannerOptions& o,
                                            const std::optional<OrientationInterval>& start_theta) const {
  const ObjectFootprint* fp = scene.obstacles.empty() ? nullptr : &footprint(k);
  const auto t0 = std::chrono::steady_clock::now();
  const BoundPropagator& prop = *propagators_[k];
  const std::optional<Workspace>& ws = scene.workspace;
  const OrientationInterval theta0 =
      start_theta ? *start_theta : OrientationInterval{theta_of(k, start.psi), theta_of(k, start.psi)};
  ContactPlan best;
  best.contact = static_cast<int>(k);
  best.theta_start = 0.5 * (theta0.lower + theta0.upper);
  best.theta_target = nearest_branch(theta_of(k, goal.psi), best.theta_start);
  const ContactPoint c0 = contact_position(k, start), c1 = contact_position(k, goal);
  PullState x0;
  x0 << c0.x, c0.y, theta0.upper, theta0.lower, 0.0;
  const bool with_tolerance = o.goal_tolerance > 0.0;
  std::vector<double> lengths{0.0};
  if (with_tolerance) lengths.insert(lengths.end(), o.approach_lengths.begin(), o.approach_lengths.end());
  // The stable heading into the goal: rho = 0 there.
  const double phi_goal = best.theta_target + kPi;
  const Eigen::Vector4d goal_target(c1.x, c1.y, best.theta_target, best.theta_target);
  bool have = false;
  for (double L : lengths) {
    const ContactPoint pre{c1.x - L * std::cos(phi_goal), c1.y - L * std::sin(phi_goal)};
    if (L > 0.0 && ws && !ws->contains(pre.x, pre.y)) continue;  // the approach would start outside
    const Eigen::Vector4d target(pre.x, pre.y, best.theta_target, best.theta_target);
    // The approach as chords of at most d_max: the same guarantee as one
    // segment (the flows compose), finer covers for the obstacle test.
    const int tail = L > 0.0 ? static_cast<int>(std::ceil(L / o.ddp.d_max - 1e-9)) : 0;
    for (double r : o.turning_radii) {
      // Stable pulling: rho = 0, i.e. phi = theta + pi.
      const DubinsPath init = shortest_dubins({c0.x, c0.y, best.theta_start + kPi},
                                              {pre.x, pre.y, best.theta_target + kPi}, r);
      ContactPlan cand;
      cand.contact = best.contact;
      cand.theta_start = best.theta_start;
      cand.theta_target = best.theta_target;
      cand.ddp = solve_pull_ddp(prop.upper(), prop.lower(), x0, target, resample(init, o.steps, o.ddp.d_max), o.cost,
                                o.ddp);
      // A zero-length step moves nothing; its heading is arbitrary (the optimiser
      // leaves it wherever the regularised steps pushed it): copy the previous one.
      for (size_t i = 1; i < cand.ddp.U.size(); ++i)
        if (cand.ddp.U[i][0] == 0.0) cand.ddp.U[i][1] = cand.ddp.U[i - 1][1];
      for (int i = 0; i < tail; ++i) {
        const PullControl u(L / tail, phi_goal);
        cand.ddp.U.push_back(u);
        cand.ddp.X.push_back(pull_step(prop.upper(), prop.lower(), cand.ddp.X.back(), u));
      }
      for (const auto& u : cand.ddp.U) cand.segments.push_back({u[0], u[1]});
      cand.guarantee = prop.propagate(c0, theta0, cand.segments, o.propagation);
      // The plan is judged by its guarantee: the final cost with the accurately
      // propagated bounds in place of the optimiser's first-order ones.
      PullState xg = cand.ddp.X.back();
      xg[2] = cand.guarantee.final_bounds().upper;
      xg[3] = cand.guarantee.final_bounds().lower;
      cand.guaranteed_cost = pull_final_cost(xg, goal_target, o.cost);
      cand.approach_length = L;
      cand.approach_segments = tail;
      const OrientationInterval end = cand.guarantee.final_bounds();
      cand.goal_deviation = std::max(end.upper - best.theta_target, best.theta_target - end.lower);
      const BoundsAlongPath::Node& last = cand.guarantee.nodes.back();
      cand.position_error = std::hypot(last.x - c1.x, last.y - c1.y);
      // Without obstacles a plan that stops short is still a plan (ranked by
      // cost); with them it is not acceptable. A tolerance needs both.
      const bool reaches = cand.position_error <= o.position_tolerance;
      cand.reaches_goal = !fp || reaches;
      cand.meets_tolerance = !with_tolerance || (cand.goal_deviation <= o.goal_tolerance && reaches);
      cand.inside_workspace = true;
      if (ws)
        for (const auto& X : cand.ddp.X) cand.inside_workspace = cand.inside_workspace && ws->contains(X[0], X[1]);
      if (fp && cand.inside_workspace) cand.clearance = check_clearance(scene, *fp, cand.guarantee, o.footprint);
      if (!have || better_plan(cand, best, with_tolerance)) {
        cand.radius = r;
        cand.dubins_word = init.word_name();
        best = std::move(cand);
        have = true;
      }
    }
    if (best.acceptable() && best.meets_tolerance) break;  // shorter approaches first
  }
  best.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

Plan PullPlanner::plan(const ObjectPose& start, const ObjectPose& goal, const std::optional<Workspace>& ws,
                       const PlannerOptions& o) const {
  Scene scene;
  scene.workspace = ws;
  return plan(start, goal, scene, o);
}

Plan PullPlanner::plan(const ObjectPose& start, const ObjectPose& goal, const Scene& scene,
                       const PlannerOptions& o) const {
  const std::optional<Workspace>& ws = scene.workspace;
  throw_if_invalid(o);
  if (const std::vector<std::string> broken = scene.validate(); !broken.empty())
    throw std::invalid_argument(options::joined(broken));
  const auto t0 = std::chrono::steady_clock::now();
  Plan p;
  if (ws && (!ws->contains(start.x, start.y) || !ws->contains(goal.x, goal.y))) {
    // Nothing to plan: no pull that starts or ends there stays inside.
    p.status = PlanStatus::NoPlanInsideWorkspace;
    p.message = std::string("the ") + (ws->contains(start.x, start.y) ? "goal" : "start") +
                " pose's origin lies outside the workspace";
    p.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return p;
  }
  std::vector<size_t> todo;
  for (size_t k : o.contacts)
    if (k >= propagators_.size())
      throw std::invalid_argument("planner: contact " + std::to_string(k) + " does not exist (the object has " +
                                  std::to_string(propagators_.size()) + ")");
  for (size_t k = 0; k < propagators_.size(); ++k) {
    const bool wanted = o.contacts.empty() || std::find(o.contacts.begin(), o.contacts.end(), k) != o.contacts.end();
    if (wanted && propagators_[k]) todo.push_back(k);
  }
  // Contacts are independent: plan them on up to `threads` threads. Each
  // result goes to its own slot and the choice below runs in contact order,
  // so the plan does not depend on the thread count.
  p.candidates.resize(todo.size());
  std::vector<std::exception_ptr> errors(todo.size());
  auto work = [&](size_t i) {
    try {
      p.candidates[i] = plan_valid_contact(todo[i], start, goal, scene, o, std::nullopt);  // checked above
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t threads = std::min<size_t>(todo.size(), o.threads > 0 ? static_cast<size_t>(o.threads) : hw);
  if (threads <= 1) {
    for (size_t i = 0; i < todo.size(); ++i) work(i);
  } else {
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    for (size_t t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        for (size_t i; (i = next.fetch_add(1)) < todo.size();) work(i);
      });
    for (auto& th : pool) th.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  const bool with_tolerance = o.goal_tolerance > 0.0;
  for (size_t i = 0; i < p.candidates.size(); ++i) {
    const ContactPlan& c = p.candidates[i];
    if (c.acceptable() &&
        (p.chosen < 0 || better_plan(c, p.candidates[static_cast<size_t>(p.chosen)], with_tolerance)))
      p.chosen = static_cast<int>(i);
  }
  bool any_inside = false;
  for (const ContactPlan& c : p.candidates) any_inside = any_inside || c.inside_workspace;
  if (p.candidates.empty()) {
    p.status = PlanStatus::NoFeasibleContact;
    p.message = "the class is empty at every contact considered of '" + object_->name + "'";
  } else if (p.chosen < 0 && !any_inside) {
    p.status = PlanStatus::NoPlanInsideWorkspace;
    p.message = "no contact's plan keeps the contact path inside the workspace";
  } else if (p.chosen < 0) {
    p.status = PlanStatus::Blocked;
    for (const ContactPlan& c : p.candidates)
      if (c.inside_workspace) {
        char b[96];
        std::snprintf(b, sizeof b, "ends %.4g mm from the goal", c.position_error * 1000.0);
        p.message = "no plan is proven clear of the obstacles and reaching the goal (contact " +
                    std::to_string(c.contact) + ": " + (c.clearance.clear ? std::string(b) : c.clearance.message()) +
                    ")";
        break;
      }
  } else if (!p.best()->meets_tolerance) {
    p.status = PlanStatus::CannotGuarantee;
    char b[160];
    std::snprintf(b, sizeof b, "the best plan (contact %d) guarantees %.4g deg (tolerance %.4g) and ends %.4g mm from the goal",
                  p.best()->contact, p.best()->goal_deviation * 180.0 / kPi, o.goal_tolerance * 180.0 / kPi,
                  p.best()->position_error * 1000.0);
    p.message = b;
  } else {
    p.status = PlanStatus::Planned;
    p.message = "contact " + std::to_string(p.best()->contact) + ", DDP " + to_string(p.best()->ddp.status);
  }
  p.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace pullbounds
