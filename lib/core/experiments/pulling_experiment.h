#pragma once
// The paper's tabletop pulling experiment in simulation (docs/theory.md §7):
// random start/goal object poses in the workspace (seeded), a plan over every
// contact (pullbounds::PullPlanner), each plan executed in the true-motion
// simulator with a random distribution of the class, and the outcome
// measured against the goal and against the plan's guaranteed bounds.
//
// Poses: start uniform in the workspace shrunk by `margin`; goal at a
// uniform distance in [min_distance, max_distance] in a uniform direction
// from the start (redrawn until inside the shrunk workspace); orientations
// uniform in [-pi, pi). Deterministic for a given seed. Not thread-safe.

#include "pullbounds/planner.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pullbounds::experiments {

struct PullingExperimentOptions {
  std::string object;                      // empty: the table's first object
  std::string class_spelling = "fraction:0.25";
  int trials = 80;
  uint64_t seed = 2017;
  Workspace workspace{0.91, 0.61};         // m
  double margin = 0.1;                     // m
  double min_distance = 0.15, max_distance = 0.45;  // m, start to goal
  int figure_trial = 0;                    // trial whose every step is recorded
  double violation_tolerance = 1e-6;       // rad, beyond the bounds counts as a violation
  double simulation_tolerance = 1e-9;      // rad per step of the true-motion integrator
  PlannerOptions planner;  // planner.goal_tolerance > 0: plans must prove it (PlanStatus::CannotGuarantee otherwise)
  // Closed loop (0: off): every `feedback_every` executed segments the robot
  // observes theta with an error of at most `sensor_noise` (rad; the
  // simulated error is uniform in [-S, S], seeded), intersects the predicted
  // bounds with [observed - S, observed + S] and replans the remaining steps
  // from there with the same contact. Each trial then runs open loop (the
  // figures above) and closed loop (ClosedLoopRecord).
  int feedback_every = 0;
  double sensor_noise = 0;
  // Throws std::invalid_argument naming the field and the rule.
  void validate() const;
};

struct ClosedLoopRecord {
  bool executed = false;
  double orientation_error_deg = 0, position_error_mm = 0, final_width_deg = 0;
  int replans = 0;      // observations followed by a replan
  int adopted = 0;      // replans whose plan beat the rest of the plan in force (guaranteed cost)
  int violations = 0;  // nodes where the simulated theta left the bounds in force
};

struct TrialRecord {
  int trial = 0;
  PlanStatus status = PlanStatus::NoFeasibleContact;
  int contact = -1;
  ObjectPose start, goal, final_pose;  // final: simulated
  double guaranteed_cost = 0, plan_ms = 0, length_m = 0;
  double position_error_mm = 0, orientation_error_deg = 0, final_width_deg = 0;
  int violations = 0;  // nodes where the simulated theta left [l, u]
  bool meets_tolerance = true;  // the plan proves the goal tolerance (always, without one)
  double goal_deviation_deg = 0;  // the plan's guaranteed max |theta - goal| at the end
  ClosedLoopRecord closed_loop;
};

struct FigureRow {
  double s, x, y, lower, upper, theta_true, u_pred, l_pred;
};

struct PullingExperimentResult {
  PullingExperimentOptions options;
  std::string table_path, class_key;
  std::vector<TrialRecord> trials;
  std::vector<FigureRow> figure;  // the figure trial, if it was planned
  int planned = 0, violations = 0, nodes_checked = 0;
  int within_tolerance = 0;  // planned trials whose plan proves the goal tolerance
};

PullingExperimentResult run_pulling_experiment(const Table& table, const PullingExperimentOptions& options,
                                               const std::function<void(int done, int total)>& progress = {});

// reports/pulling.json (stable keys: trials, planned, position_error_mm,
// orientation_error_deg, final_width_deg, bound_violations, plan_ms, ...).
std::string pulling_json(const PullingExperimentResult& r);
std::string pulling_trials_csv(const PullingExperimentResult& r);
std::string pulling_figure_csv(const PullingExperimentResult& r);

}  // namespace pullbounds::experiments
