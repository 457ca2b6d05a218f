#pragma once
/// \file
/// Convergent pulling plans (docs/theory.md §7): choose a contact of the object
/// and a pull that brings the object from a start pose to a goal pose with
/// both orientation bounds collapsing onto the goal orientation.
///
/// Poses here are OBJECT poses: the body frame's origin (x, y) in the world (m)
/// and the body rotation psi (rad). For contact k with body position c_k and
/// CoP b_k, the contact is at (x, y) + R(psi) c_k and theta (docs/theory.md §2) is
/// psi + angle(b_k - c_k).
///
/// Per contact: target theta on the branch nearest the start theta; initial
/// guess from the shortest Dubins path between the stable pull headings
/// (phi = theta + pi) at start and goal, resampled to N chords, for each of a
/// few turning radii; control-limited DDP (pull_ddp.h) from each. Every
/// plan's guaranteed bounds come from the accurate propagation
/// (propagation.h), not from the optimiser's first-order rollout, and plans
/// are ranked by their guaranteed cost: the final cost with those bounds in
/// place of the first-order ones (the two differ where |alpha'| d is large,
/// e.g. near the unstable pose). Per contact the best acceptable plan is
/// kept (else the best one, flagged); over contacts, the best acceptable
/// plan; none is a status, not an error. Acceptable: the contact path stays
/// inside the workspace and, with obstacles (Scene, scene.h), every segment
/// is proven clear of them for every motion the bounds allow
/// (swept_footprint.h).
///
/// Goal tolerance (PlannerOptions::goal_tolerance T > 0): the plan must prove
/// |theta - theta_goal| <= T at the end for every admissible motion. The
/// planner then also tries an approach: DDP to the pre-goal point a length L
/// behind the goal along the stable heading phi_g = theta_goal + pi, then a
/// straight pull of L along phi_g into the goal. Along that pull rho = theta -
/// theta_goal, so both bounds flow towards theta_goal, the stable pulling
/// equilibrium; the guarantee is the propagation's, as for every plan. The
/// lengths of PlannerOptions::approach_lengths are tried in order after L = 0,
/// stopping at the first that meets T; a plan that meets none answers
/// PlanStatus::CannotGuarantee with the smallest deviation found.

#include "pullbounds/dubins.h"
#include "pullbounds/propagation.h"
#include "pullbounds/pull_ddp.h"
#include "pullbounds/scene.h"
#include "pullbounds/swept_footprint.h"
#include "pullbounds/table.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct ObjectPose {
  double x = 0, y = 0;  ///< body-frame origin, world, m
  double psi = 0;       ///< body rotation, rad
};

struct PlannerOptions {
  int steps = 100;                               ///< N
  int threads = 0;                               ///< contacts planned in parallel; 0 = all cores
  std::vector<size_t> contacts;                  ///< plan() considers only these (empty: all)
  std::vector<double> turning_radii{0.05, 0.1, 0.2};  ///< m, Dubins initial guesses
  static constexpr size_t kMaxTurningRadii = 16;
  PullCost cost;
  DdpOptions ddp;
  PropagationOptions propagation;
  /// rad; > 0: the plan must prove |theta - theta_goal| <= goal_tolerance at
  /// the end (see the file comment); 0: no requirement.
  double goal_tolerance = 0;
  /// m; with a goal_tolerance or obstacles, a plan must also bring the
  /// contact within this of the goal's contact position (exact: the contact
  /// path is commanded), or it is not acceptable (a plan that stops short is
  /// trivially clear of the obstacles).
  double position_tolerance = 0.005;
  /// m, tried in order after 0 when goal_tolerance > 0 (each <= 10 m).
  std::vector<double> approach_lengths{0.02, 0.05, 0.1, 0.15, 0.25, 0.4};
  static constexpr size_t kMaxApproachLengths = 32;
  FootprintOptions footprint;  ///< the obstacle test's covers
  /// Every broken rule as "PlannerOptions::field = value: rule" (empty: valid);
  /// plan() and plan_contact() throw std::invalid_argument with all of them.
  std::vector<std::string> validate() const;
};

struct ContactPlan {
  int contact = 0;
  double theta_start = 0, theta_target = 0;  ///< rad, docs/theory.md §2 theta of this contact
  double radius = 0;                         ///< turning radius of the kept initial guess, m
  std::string dubins_word;
  DdpResult ddp;                             ///< controls, first-order states, cost, status
  double guaranteed_cost = 0;                ///< final cost with the propagated bounds (how plans are ranked)
  std::vector<Segment> segments;             ///< the controls as a path
  BoundsAlongPath guarantee;                 ///< accurate propagation of the bounds
  bool inside_workspace = true;
  Clearance clearance;                       ///< against the scene's obstacles (clear without obstacles)
  double approach_length = 0;                ///< m, the final straight pull (0: none)
  int approach_segments = 0;                 ///< the last approach_segments segments are that pull
  /// max(upper - theta_target, theta_target - lower) at the end, rad: the
  /// guaranteed orientation error bound at the goal.
  double goal_deviation = 0;
  double position_error = 0;                 ///< m, contact's end to the goal's contact position
  /// position_error <= position_tolerance (true without obstacles: then a
  /// plan that stops short is still ranked by its cost).
  bool reaches_goal = true;
  /// goal_deviation <= goal_tolerance and position_error <= position_tolerance
  /// (true without a goal_tolerance).
  bool meets_tolerance = true;
  bool acceptable() const { return inside_workspace && clearance.clear && reaches_goal; }
  double milliseconds = 0;                   ///< planning time for this contact (all radii and lengths)
};

/// Planned: an acceptable plan (meeting the goal tolerance, if any).
/// NoPlanInsideWorkspace: every plan leaves the workspace.
/// NoFeasibleContact: the class is empty at every contact considered.
/// Blocked ("no_collision_free_plan"): inside, but none proven clear of the
///   obstacles while reaching the goal (PlannerOptions::position_tolerance).
/// CannotGuarantee: acceptable plans, none proving the goal tolerance; the
///   chosen one is the acceptable plan with the smallest goal_deviation.
enum class PlanStatus { Planned, NoPlanInsideWorkspace, NoFeasibleContact, Blocked, CannotGuarantee };
const char* to_string(PlanStatus status);

struct Plan {
  PlanStatus status = PlanStatus::NoFeasibleContact;
  std::string message;
  int chosen = -1;                   ///< index into candidates, -1 if none
  std::vector<ContactPlan> candidates;  ///< one per contact whose class is not empty
  double milliseconds = 0;           ///< all contacts
  const ContactPlan* best() const { return chosen >= 0 ? &candidates[static_cast<size_t>(chosen)] : nullptr; }
  bool usable() const { return status == PlanStatus::Planned && best() != nullptr; }
};

class PullPlanner {
 public:
  /// Throws TableError for an unknown object or class. The planner keeps its
  /// own copy of the object's entry: it does not refer to the table afterwards
  /// (PullPlanner(Table::open(path), ...) is fine).
  PullPlanner(const Table& table, const std::string& object, const std::string& class_key);
  /// From an entry built in memory (e.g. pullbounds::online::table_entry), no table file.
  PullPlanner(ObjectEntry object, const std::string& class_key);

  const ObjectEntry& object() const { return *object_; }
  size_t contacts() const { return object_->contacts.size(); }
  bool feasible(size_t contact) const { return propagators_[contact].has_value(); }

  /// docs/theory.md §2 theta of contact k at an object pose, and the contact position.
  double theta_of(size_t contact, double psi) const;
  ContactPoint contact_position(size_t contact, const ObjectPose& pose) const;
  /// Object pose from the contact's position and theta.
  ObjectPose object_pose(size_t contact, const ContactPoint& c, double theta) const;

  /// Thread-safe (const); plan() runs plan_contact for the contacts on
  /// options.threads threads, with a result independent of that number.
  ContactPlan plan_contact(size_t contact, const ObjectPose& start, const ObjectPose& goal,
                           const std::optional<Workspace>& workspace, const PlannerOptions& options = {}) const;
  Plan plan(const ObjectPose& start, const ObjectPose& goal, const std::optional<Workspace>& workspace,
            const PlannerOptions& options = {}) const;
  /// With a scene (workspace, obstacles, finger). start_theta: the start
  /// orientation is only known to lie in this interval (theta of `contact`,
  /// rad; e.g. after an observation); by default it is exactly theta_of(start.psi).
  /// Throws std::invalid_argument for an invalid scene (Scene::validate).
  ContactPlan plan_contact(size_t contact, const ObjectPose& start, const ObjectPose& goal, const Scene& scene,
                           const PlannerOptions& options = {},
                           const std::optional<OrientationInterval>& start_theta = std::nullopt) const;
  Plan plan(const ObjectPose& start, const ObjectPose& goal, const Scene& scene,
            const PlannerOptions& options = {}) const;

  /// The footprint of contact k (swept_footprint.h), for checking plans.
  /// Throws std::invalid_argument when the entry has no outline.
  const ObjectFootprint& footprint(size_t contact) const;
  const BoundPropagator* propagator(size_t contact) const {
    return propagators_.at(contact) ? &*propagators_[contact] : nullptr;
  }

 private:
  /// plan_contact after its checks (contact, options, scene, start_theta): plan() checks once for all contacts.
  ContactPlan plan_valid_contact(size_t contact, const ObjectPose& start, const ObjectPose& goal, const Scene& scene,
                                 const PlannerOptions& options,
                                 const std::optional<OrientationInterval>& start_theta) const;

  std::shared_ptr<const ObjectEntry> object_;
  std::vector<std::optional<BoundPropagator>> propagators_;  ///< empty where the class is empty
  std::vector<double> cop_angle_;                            ///< body angle of contact -> CoP
  std::vector<std::optional<ObjectFootprint>> footprints_;  ///< empty without an outline
};

/// theta + 2 pi n nearest to reference.
double nearest_branch(double theta, double reference);

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
