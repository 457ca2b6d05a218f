#pragma once
/// \file
/// Pulling among obstacles: a global planner for scenes where the Dubins +
/// DDP route of planner.h is blocked (docs/planning.md). Its own library
/// (pullbounds::clutter) because it needs OMPL; the runtime library does not.
///
/// Search. OMPL's SST (control-based, asymptotically near-optimal) over the
/// state (x, y, l, u): the contact position (m) and the guaranteed theta
/// bounds (rad). A control is a commanded deviation rho_c in [-max_rho,
/// max_rho] held for 1..max_steps steps of `step` metres; each step pulls
/// along phi = (l + u)/2 + pi - rho_c, a straight segment, and its successor
/// state is the certified propagation of the bounds over it (propagation.h),
/// so every state the tree holds is a guarantee, not an estimate. A step is
/// valid when the finger's path stays in the workspace, the bounds stay
/// narrower than max_width, and the segment is proven clear of every
/// obstacle for every motion those bounds allow (swept_footprint.h).
///
/// Goal. The pre-goal point P = c_goal - approach (cos phi_g, sin phi_g),
/// phi_g = theta_goal + pi, reached within goal_radius with the bounds'
/// midpoint within goal_orientation of theta_goal. The plan then pulls
/// straight to P and along phi_g into the goal (the approach: rho -> 0, both
/// bounds flow to theta_goal), and is accepted only after the whole path is
/// propagated again from the start and checked (clearance, workspace,
/// position, goal tolerance): the search's states are not trusted on their
/// own. Shortcuts then straighten it: up to shortcut_attempts times, the
/// path between two random nodes (outside the approach) is replaced by the
/// straight chord between them, and the whole plan judged again; a
/// candidate is kept only if it is still good and shorter. DDP (pull_ddp.h)
/// then refines the path (its controls as the
/// initial guess) and the refinement replaces it only if it is acceptable too
/// and cheaper.
///
/// Turns. Up to max_contacts contacts are searched, each with its own SST
/// tree, the cheapest direct plans first. They take turns of
/// slice_iterations iterations, so a contact whose search is stuck does not
/// hold up the others. A search that reaches the goal goes on for
/// iterations_after_solution iterations (SST keeps improving) and is judged
/// at once; the first good plan ends the call. A search that never reaches
/// the goal stops after max_iterations.
///
/// Determinism. OMPL draws from one process-wide seed (set once, from the
/// first call's options.seed) and every stop is an iteration count (the
/// time limit is a safety net only), so a process that makes the same calls
/// in the same order gets the same plans. Not thread-safe: one call at a time.

#include "pullbounds/planner.h"

#include <cstdint>
#include <string>
#include <vector>

namespace pullbounds::clutter {

struct ClutterOptions {
  PlannerOptions planner;        ///< the DDP route, goal tolerance, footprint covers
  double step = 0.01;            ///< m per propagation step
  double max_rho = 1.2;          ///< rad, |commanded deviation|
  int max_steps = 10;            ///< steps per control
  double max_width = 0.6;        ///< rad, bounds wider than this are not a useful state
  double approach = 0.1;         ///< m, the final straight pull
  double goal_radius = 0.03;     ///< m, contact to the pre-goal point (then straight to it)
  double goal_orientation = 0.3; ///< rad, bounds' midpoint to theta_goal at the pre-goal point
  double goal_bias = 0.1;
  double selection_radius = 0.03, pruning_radius = 0.01;  ///< SST, state metric (m; rad count 0.05 m)
  long max_iterations = 30000;   ///< per contact, before its tree first reaches the goal
  long iterations_after_solution = 4000;  ///< SST goes on improving this long after it first reaches the goal
  long slice_iterations = 5000;  ///< the contacts' searches take turns of this many iterations
  int shortcut_attempts = 100;   ///< straight chords tried between nodes of a found path (0: none)
  double time_limit = 10.0;      ///< s, per call (safety net)
  int max_contacts = 4;          ///< contacts searched, cheapest DDP plans first
  uint32_t seed = 2017;
  /// Every broken rule as "ClutterOptions::field = value: rule" (empty: valid).
  std::vector<std::string> validate() const;
};

struct ClutterResult {
  PlanStatus status = PlanStatus::NoFeasibleContact;
  std::string message;
  std::string method;         ///< "ddp" (the route of planner.h), "sst" or "sst+ddp"; "" without a plan
  ContactPlan plan;           ///< valid when status is Planned or CannotGuarantee
  bool has_plan = false;
  long iterations = 0;        ///< SST iterations over all contacts searched
  double milliseconds = 0;
  bool usable() const { return status == PlanStatus::Planned && has_plan; }
  /// As a Plan of planner.h (the plan as its one, chosen candidate), for code that reports plans.
  Plan as_plan() const;
};

/// Throws std::invalid_argument for invalid options or scene.
ClutterResult plan_in_clutter(const PullPlanner& planner, const ObjectPose& start, const ObjectPose& goal,
                              const Scene& scene, const ClutterOptions& options = {});

}  // namespace pullbounds::clutter
