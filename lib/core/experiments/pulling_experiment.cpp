#include "experiments/pulling_experiment.h"
#include "pullbounds/angles.h"

#include "geometry/random.h"
#include "io/json_text.h"
#include "simulate/table_contact.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace pullbounds::experiments {

void PullingExperimentOptions::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("pulling experiment: " + what); };
  if (trials < 1) fail("trials = " + std::to_string(trials) + ": must be >= 1");
  if (!(margin >= 0.0)) fail("margin must be >= 0 (m)");
  if (!(workspace.width > 2 * margin && workspace.height > 2 * margin))
    fail("workspace must exceed twice the margin in both directions");
  if (!(min_distance > 0.0 && max_distance >= min_distance)) fail("distances need 0 < min_distance <= max_distance");
  if (!(min_distance < std::hypot(workspace.width - 2 * margin, workspace.height - 2 * margin)))
    fail("min_distance does not fit inside the workspace");
  if (!(violation_tolerance > 0.0 && simulation_tolerance > 0.0)) fail("tolerances must be > 0");
  if (!(feedback_every >= 0 && feedback_every <= 100000)) fail("feedback_every must be in 0..100000 (0: open loop)");
  if (!(sensor_noise >= 0.0 && sensor_noise <= kPi / 2)) fail("sensor_noise must be in [0, pi/2] rad");
  if (feedback_every > 0 && !(sensor_noise >= 0.0)) fail("closed loop needs a sensor noise bound");
}

namespace {

struct Stats {
  double mean = 0, std = 0, median = 0, max = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(s.std / static_cast<double>(v.size() - 1)) : 0.0;  // sample std
  std::sort(v.begin(), v.end());
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  s.max = v.back();
  return s;
}

std::string num(double v) { return io::json_number(v, 6); }

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// The closed loop of PullingExperimentOptions::feedback_every: execute K
// segments of the plan in force, observe, intersect, replan the remaining
// steps from the observed interval (same contact). The true motion is one
// distribution throughout, simulated segment by segment from the true state.
ClosedLoopRecord run_closed_loop(const PullPlanner& planner, const ContactPlan& first, const ContactPoint& start,
                                 const ObjectPose& goal, const Workspace& ws, const simulate::TrueMotion& motion,
                                 const PullingExperimentOptions& o, geometry::Random& noise) {
  ClosedLoopRecord rec;
  const size_t k = static_cast<size_t>(first.contact);
  const size_t total = first.segments.size();
  const int K = o.feedback_every;
  ContactPlan plan = first;
  size_t at = 0;  // index into plan.segments
  ContactPoint contact = start;
  double theta = first.theta_start;
  OrientationInterval bounds{theta, theta};
  Scene scene;
  scene.workspace = ws;
  // Replans until the plan in force has at most K segments left, then runs
  // it out; at most `cap` replans (each covers >= 1 segment of the plan).
  const int cap = static_cast<int>(2 * total / static_cast<size_t>(K) + 2);
  for (;;) {
    const size_t left = plan.segments.size() - at;
    const bool last = left <= static_cast<size_t>(K) || rec.replans >= cap;
    const size_t n = last ? left : static_cast<size_t>(K);
    const std::vector<Segment> chunk(plan.segments.begin() + static_cast<long>(at),
                                     plan.segments.begin() + static_cast<long>(at + n));
    const auto truth = motion.simulate(contact, theta, chunk, o.simulation_tolerance);
    for (size_t i = 1; i < truth.size(); ++i) {
      const auto& g = plan.guarantee.nodes[at + i].bounds;
      if (truth[i].theta < g.lower - o.violation_tolerance || truth[i].theta > g.upper + o.violation_tolerance)
        ++rec.violations;
    }
    contact = {truth.back().x, truth.back().y};
    theta = truth.back().theta;
    bounds = plan.guarantee.nodes[at + n].bounds;
    at += n;
    if (last) break;
    // Observe: |error| <= S, so theta is in [obs - S, obs + S] and in the prediction.
    const double observed = theta + noise.uniform(-o.sensor_noise, o.sensor_noise);
    const OrientationInterval seen{std::max(bounds.lower, observed - o.sensor_noise),
                                   std::min(bounds.upper, observed + o.sensor_noise)};
    if (!(seen.lower <= seen.upper)) {  // only if a bound was violated
      ++rec.violations;
      continue;
    }
    bounds = seen;
    // The remaining optimised steps (the approach, if any, is planned anew).
    const size_t tail = static_cast<size_t>(plan.approach_segments);
    const size_t ddp_left = plan.segments.size() - std::min(plan.segments.size(), at + tail);
    // The same approach (or none) as the plan in force, so that the steps
    // left still reach the goal; L = 0 is tried first, as always.
    PlannerOptions po = o.planner;
    po.steps = static_cast<int>(std::max<size_t>(1, ddp_left));
    po.approach_lengths.clear();
    if (plan.approach_length > 0) po.approach_lengths.push_back(plan.approach_length);
    const double mid = 0.5 * (bounds.lower + bounds.upper);
    const ObjectPose here = planner.object_pose(k, contact, mid);
    ContactPlan fresh = planner.plan_contact(k, here, goal, scene, po, bounds);
    // Or keep the plan in force: its rest, propagated from the observed
    // interval (a sub-interval of the prediction, so never wider than before).
    ContactPlan keep;
    keep.segments.assign(plan.segments.begin() + static_cast<long>(at), plan.segments.end());
    keep.guarantee = planner.propagator(k)->propagate(contact, bounds, keep.segments, o.planner.propagation);
    keep.approach_length = plan.approach_length;
    keep.approach_segments = static_cast<int>(std::min(keep.segments.size(), tail));
    double length = 0;
    for (const Segment& sg : keep.segments) length += sg.length;
    PullState xg;
    const ContactPoint gc = planner.contact_position(k, goal);
    xg << keep.guarantee.nodes.back().x, keep.guarantee.nodes.back().y, keep.guarantee.final_bounds().upper,
        keep.guarantee.final_bounds().lower, length;
    const Eigen::Vector4d target(gc.x, gc.y, fresh.theta_target, fresh.theta_target);
    keep.guaranteed_cost = pull_final_cost(xg, target, o.planner.cost);
    ++rec.replans;
    if (fresh.guaranteed_cost < keep.guaranteed_cost) {
      plan = std::move(fresh);
      ++rec.adopted;
    } else {
      plan = std::move(keep);
    }
    at = 0;
  }
  rec.executed = true;
  const ObjectPose final_pose = planner.object_pose(k, contact, theta);
  rec.position_error_mm = 1000.0 * std::hypot(final_pose.x - goal.x, final_pose.y - goal.y);
  rec.orientation_error_deg = std::abs(wrap(final_pose.psi - goal.psi)) * 180.0 / kPi;
  rec.final_width_deg = bounds.width() * 180.0 / kPi;
  return rec;
}

}  // namespace

PullingExperimentResult run_pulling_experiment(const Table& table, const PullingExperimentOptions& o,
                                               const std::function<void(int, int)>& progress) {
  o.validate();
  PullingExperimentResult res;
  res.options = o;
  res.table_path = table.path();
  res.class_key = class_key_of(o.class_spelling);
  const std::string object = o.object.empty() ? table.objects().front().name : o.object;
  res.options.object = object;
  const PullPlanner planner(table, object, o.class_spelling);
  geometry::Random rng(o.seed);
  geometry::Random noise(o.seed ^ 0x5e5e5e5eULL);  // the sensor's, apart from the trials' draws
  const Workspace& ws = o.workspace;
  for (int t = 0; t < o.trials; ++t) {
    TrialRecord rec;
    rec.trial = t;
    rec.start = {rng.uniform(o.margin, ws.width - o.margin), rng.uniform(o.margin, ws.height - o.margin),
                 rng.uniform(-kPi, kPi)};
    do {
      const double r = rng.uniform(o.min_distance, o.max_distance), a = rng.uniform(-kPi, kPi);
      rec.goal = {rec.start.x + r * std::cos(a), rec.start.y + r * std::sin(a), rng.uniform(-kPi, kPi)};
    } while (!(rec.goal.x >= o.margin && rec.goal.x <= ws.width - o.margin && rec.goal.y >= o.margin &&
               rec.goal.y <= ws.height - o.margin));
    const uint64_t distribution_seed = rng.next_bits() >> 1;
    const Plan plan = planner.plan(rec.start, rec.goal, ws, o.planner);
    rec.status = plan.status;
    rec.plan_ms = plan.milliseconds;
    if (const ContactPlan* b = plan.best()) {
      ++res.planned;
      const size_t k = static_cast<size_t>(b->contact);
      rec.contact = b->contact;
      rec.guaranteed_cost = b->guaranteed_cost;
      // Execute: the true motion under a random distribution of the class.
      const simulate::TrueMotion motion = simulate::TableContact(planner.object(), k, res.class_key)
                                              .motion(simulate::DistributionSpec::parse("random:" + std::to_string(distribution_seed)));
      const auto truth = motion.simulate(planner.contact_position(k, rec.start), b->theta_start, b->segments,
                                         o.simulation_tolerance);
      for (size_t i = 0; i < truth.size(); ++i) {
        const auto& g = b->guarantee.nodes[i].bounds;
        if (truth[i].theta < g.lower - o.violation_tolerance || truth[i].theta > g.upper + o.violation_tolerance)
          ++rec.violations;
        ++res.nodes_checked;
        if (t == o.figure_trial)
          res.figure.push_back({truth[i].s, truth[i].x, truth[i].y, g.lower, g.upper, truth[i].theta, b->ddp.X[i][2],
                                b->ddp.X[i][3]});
      }
      res.violations += rec.violations;
      const auto& end = truth.back();
      rec.length_m = end.s;
      rec.final_pose = planner.object_pose(k, {end.x, end.y}, end.theta);
      rec.position_error_mm = 1000.0 * std::hypot(rec.final_pose.x - rec.goal.x, rec.final_pose.y - rec.goal.y);
      rec.orientation_error_deg = std::abs(wrap(rec.final_pose.psi - rec.goal.psi)) * 180.0 / kPi;
      rec.final_width_deg = b->guarantee.final_bounds().width() * 180.0 / kPi;
      rec.meets_tolerance = b->meets_tolerance;
      rec.goal_deviation_deg = b->goal_deviation * 180.0 / kPi;
      if (plan.status == PlanStatus::Planned) ++res.within_tolerance;
      if (o.feedback_every > 0) rec.closed_loop =
          run_closed_loop(planner, *b, planner.contact_position(k, rec.start), rec.goal, ws, motion, o, noise);
    }
    res.trials.push_back(rec);
    if (progress) progress(t + 1, o.trials);
  }
  return res;
}

std::string pulling_json(const PullingExperimentResult& r) {
  std::vector<double> pe, oe, w, ms;
  const TrialRecord* fig = nullptr;
  for (const auto& t : r.trials) {
    ms.push_back(t.plan_ms);
    if (t.contact < 0) continue;
    pe.push_back(t.position_error_mm);
    oe.push_back(t.orientation_error_deg);
    w.push_back(t.final_width_deg);
    if (t.trial == r.options.figure_trial) fig = &t;
  }
  const Stats P = stats(pe), O = stats(oe), W = stats(w), T = stats(ms);
  std::ostringstream js;
  js << "{\n  \"table\": " << io::json_string(r.table_path) << ",\n  \"object\": " << io::json_string(r.options.object)
     << ",\n  \"class\": " << io::json_string(r.class_key) << ",\n  \"rates\": "
     << io::json_string(to_string(r.options.planner.propagation.rates)) << ",\n  \"seed\": " << r.options.seed << ",\n  \"workspace_m\": [" << num(r.options.workspace.width)
     << ", " << num(r.options.workspace.height) << "],\n  \"trials\": " << r.trials.size() << ",\n  \"planned\": "
     << r.planned << ",\n  \"position_error_mm\": {\"mean\": " << num(P.mean) << ", \"std\": " << num(P.std)
     << "},\n  \"orientation_error_deg\": {\"mean\": " << num(O.mean) << ", \"std\": " << num(O.std)
     << "},\n  \"final_width_deg\": {\"mean\": " << num(W.mean) << ", \"max\": " << num(W.max)
     << "},\n  \"bound_violations\": " << r.violations << ",\n  \"nodes_checked\": " << r.nodes_checked
     << ",\n  \"plan_ms\": {\"median\": " << num(T.median) << ", \"max\": " << num(T.max) << "},\n";
  if (r.options.planner.goal_tolerance > 0) {
    std::vector<double> dev;
    for (const auto& t : r.trials)
      if (t.contact >= 0) dev.push_back(t.goal_deviation_deg);
    const Stats D = stats(dev);
    js << "  \"goal_tolerance\": {\"tolerance_deg\": " << num(r.options.planner.goal_tolerance * 180.0 / kPi)
       << ", \"within\": " << r.within_tolerance << ", \"deviation_deg\": {\"mean\": " << num(D.mean)
       << ", \"max\": " << num(D.max) << "}},\n";
  }
  if (r.options.feedback_every > 0) {
    std::vector<double> cw, ce, cp;
    int replans = 0, adopted = 0, cviol = 0, runs = 0;
    for (const auto& t : r.trials)
      if (t.closed_loop.executed) {
        ++runs;
        cw.push_back(t.closed_loop.final_width_deg);
        ce.push_back(t.closed_loop.orientation_error_deg);
        cp.push_back(t.closed_loop.position_error_mm);
        replans += t.closed_loop.replans;
        adopted += t.closed_loop.adopted;
        cviol += t.closed_loop.violations;
      }
    const Stats W2 = stats(cw), E2 = stats(ce), P2 = stats(cp);
    js << "  \"closed_loop\": {\"feedback_every\": " << r.options.feedback_every
       << ", \"sensor_noise_deg\": " << num(r.options.sensor_noise * 180.0 / kPi) << ", \"executed\": " << runs
       << ", \"final_width_deg_mean\": " << num(W2.mean) << ", \"final_width_deg_max\": " << num(W2.max)
       << ", \"orientation_error_deg_mean\": " << num(E2.mean) << ", \"position_error_mm_mean\": " << num(P2.mean)
       << ", \"replans\": " << replans << ", \"replans_adopted\": " << adopted << ", \"bound_violations\": " << cviol
       << "},\n";
  }
  js << "  \"figure_trial\": ";
  if (fig)
    js << "{\"trial\": " << fig->trial << ", \"contact\": " << fig->contact << ", \"start\": [" << num(fig->start.x)
       << ", " << num(fig->start.y) << ", " << num(fig->start.psi) << "], \"goal\": [" << num(fig->goal.x) << ", "
       << num(fig->goal.y) << ", " << num(fig->goal.psi) << "]}";
  else
    js << "null";
  js << ",\n  \"conventions\": \"object pose = body-frame origin (m) and body rotation psi (rad); errors: final "
        "simulated pose against the goal (mean, sample std over planned trials); final_width = u - l of the "
        "guaranteed bounds at the end; plan_ms: all contacts and turning radii per start/goal pair\"\n}\n";
  return js.str();
}

std::string pulling_trials_csv(const PullingExperimentResult& r) {
  std::ostringstream csv;
  csv << "trial,status,contact,start_x,start_y,start_psi,goal_x,goal_y,goal_psi,cost,plan_ms,length_m,final_x,"
         "final_y,final_psi,position_error_mm,orientation_error_deg,final_width_deg,violations\n";
  char line[512];
  for (const auto& t : r.trials) {
    if (t.contact < 0) {
      std::snprintf(line, sizeof line, "%d,%s,,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,,%.3f,,,,,,,,\n", t.trial,
                    to_string(t.status), t.start.x, t.start.y, t.start.psi, t.goal.x, t.goal.y, t.goal.psi, t.plan_ms);
    } else {
      std::snprintf(line, sizeof line,
                    "%d,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6g,%.3f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%d\n", t.trial,
                    to_string(t.status), t.contact, t.start.x, t.start.y, t.start.psi, t.goal.x, t.goal.y, t.goal.psi,
                    t.guaranteed_cost, t.plan_ms, t.length_m, t.final_pose.x, t.final_pose.y, t.final_pose.psi,
                    t.position_error_mm, t.orientation_error_deg, t.final_width_deg, t.violations);
    }
    csv << line;
  }
  return csv.str();
}

std::string pulling_figure_csv(const PullingExperimentResult& r) {
  std::ostringstream csv;
  csv << "s,x,y,lower,upper,theta_true,u_pred,l_pred\n";
  char line[320];
  for (const auto& f : r.figure) {
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", f.s, f.x, f.y, f.lower, f.upper,
                  f.theta_true, f.u_pred, f.l_pred);
    csv << line;
  }
  return csv.str();
}

}  // namespace pullbounds::experiments
