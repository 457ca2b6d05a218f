#pragma once
/// \file
/// Names and version of the HDF5 table layout, shared by the writer (core) and
/// the reader (runtime) so that both speak one schema. tables/SCHEMA.md is the
/// prose version of this header; change both together and bump the version:
/// minor for additions a reader may ignore, major for anything else.

#include "pullbounds/visibility.h"

#include <cstddef>
#include <cstdio>
#include <string>

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds::schema {

/// The schema version written (CHANGELOG.md, "Table schema", lists what each
/// version added and what an older reader makes of it).
inline constexpr int kMajor = 2;
inline constexpr int kMinor = 2;

inline constexpr const char* kFormatTable = "pullbounds-table";
inline constexpr const char* kFormatDiscretization = "pullbounds-discretization";
inline constexpr const char* kFormatSweep = "pullbounds-sweep";

/// Root attributes.
inline constexpr const char* kAttrFormat = "format";
inline constexpr const char* kAttrSchemaMajor = "schema_major";
inline constexpr const char* kAttrSchemaMinor = "schema_minor";
inline constexpr const char* kAttrGenerator = "generator_version";
inline constexpr const char* kAttrGitCommit = "git_commit";
inline constexpr const char* kAttrConfigName = "config_name";
inline constexpr const char* kAttrConfigSha256 = "config_sha256";
inline constexpr const char* kAttrUnits = "units";
inline constexpr const char* kAttrConventions = "conventions";
inline constexpr const char* kAttrClasses = "classes";  // comma-separated class keys
inline constexpr const char* kAttrShard = "shard";      // "k/n" in partial sweep files

inline constexpr const char* kUnits =
    "length m; angle rad; omega rad per metre of contact travel, counter-clockwise positive";
inline constexpr const char* kConventions =
    "body frame: object coordinates. contact frame at rho: contact at origin, pull along +y, "
    "CoP at d (sin rho, -cos rho); rho = 0 stable, rho = pi unstable. world: theta = angle of "
    "contact->CoP, phi = pull heading, rho = wrap(theta - phi + pi), theta' = omega(rho). "
    "alpha = omega_hi (upper), beta = omega_lo (lower).";

/// Datasets and groups.
inline constexpr const char* kConfigText = "config_text";
inline constexpr const char* kObjects = "objects";
inline constexpr const char* kOutlineVertices = "outline_vertices";  // (V, 2)
inline constexpr const char* kOutlineOffsets = "outline_offsets";    // (P + 1,) int32
inline constexpr const char* kSupport = "support";                   // (N, 2)
inline constexpr const char* kContacts = "contacts";                 // (K, 2)
inline constexpr const char* kCops = "cops";                         // (K, 2)
inline constexpr const char* kContact = "contact";                   // (2,) per contact group
inline constexpr const char* kCop = "cop";                           // (2,) per contact group
inline constexpr const char* kContactPrefix = "contact_";            // contact_000 ... (contact_group)
inline constexpr const char* kRho = "rho";                           // (S,)
inline constexpr const char* kOmegaLo = "omega_lo";                  // (S,)
inline constexpr const char* kOmegaHi = "omega_hi";                  // (S,)
inline constexpr const char* kStatus = "status";                     // (S,) int32: 0 ok, 1 infeasible, 2 failed
inline constexpr const char* kUpper = "upper";                       // fit group of alpha
inline constexpr const char* kLower = "lower";                       // fit group of beta
inline constexpr const char* kCoeffA = "a";                          // (K + 1,)
inline constexpr const char* kCoeffB = "b";                          // (K + 1,)
/// Certified cells (schema 2.0), per class group; cell c is [rho_cells[c], rho_cells[c+1]].
inline constexpr const char* kRhoCells = "rho_cells";      // (C + 1,): the dense grid, refined at 0 and +-pi
inline constexpr const char* kCellUpper = "cell_upper";    // (C, 2): omega_hi <= [c,0] + [c,1] sin(rho)
inline constexpr const char* kCellLower = "cell_lower";    // (C, 2): omega_lo >= [c,0] + [c,1] sin(rho)
inline constexpr const char* kCellKind = "cell_kind";      // (C,) int32: 0 constant, 1 sine, 2 affine
inline constexpr const char* kCellStatus = "cell_status";  // (C,) int32: as status
/// Outer cells (schema 2.2), per class group, present when dominates = "outer":
/// the continuous object's omega range, same (k0, k1) form on their own grid.
inline constexpr const char* kOuterRhoCells = "outer_rho_cells";  // (C' + 1,)
inline constexpr const char* kOuterUpper = "outer_upper";          // (C', 2)
inline constexpr const char* kOuterLower = "outer_lower";          // (C', 2)
inline constexpr const char* kOuterKind = "outer_kind";            // (C',) int32: 0 constant, 1 sine
inline constexpr const char* kOuterStatus = "outer_status";        // (C',) int32: as status
inline constexpr const char* kAttrDominates = "dominates";         // class attr: "inner_cells" or "outer" (2.2)
inline constexpr const char* kDominatesInner = "inner_cells";
inline constexpr const char* kDominatesOuter = "outer";
/// Integrity (schema 2.0): SHA-256 over every dataset and numeric attribute, root attribute.
inline constexpr const char* kAttrDigest = "content_sha256";

/// Object attributes.
inline constexpr const char* kAttrGridSpacing = "grid_spacing";
inline constexpr const char* kAttrOutlineType = "outline_type";
inline constexpr const char* kAttrCopRule = "cop_rule";
inline constexpr const char* kAttrPressPullWeight = "press_pull_weight";
inline constexpr const char* kAttrPeshkinDiscVertices = "peshkin_disc_vertices";
inline constexpr const char* kAttrPeshkinGridSpacing = "peshkin_grid_spacing";
/// Class-group attributes.
inline constexpr const char* kAttrFeasible = "feasible";   // 1 if every rho solved, 0 if class empty
inline constexpr const char* kAttrNPoints = "n_points";
inline constexpr const char* kAttrMassCap = "mass_cap";
/// Fit-group attributes.
inline constexpr const char* kAttrOrder = "order";
inline constexpr const char* kAttrFitMethod = "method";
inline constexpr const char* kAttrErrorSamples = "max_error_samples";  // rad/m
inline constexpr const char* kAttrErrorCheck = "max_error_check";      // rad/m
inline constexpr const char* kAttrCheckPoints = "check_points";
inline constexpr const char* kAttrViolationCheck = "max_violation_check";  // rad/m, conservative side
inline constexpr const char* kAttrKinkZero = "kink_zero";  // coefficient of |sin(rho/2)|, since 1.1
inline constexpr const char* kAttrKinkPi = "kink_pi";      // coefficient of |cos(rho/2)|, since 1.1
inline constexpr const char* kAttrCellMargin = "min_cell_margin";  // rad/m, proven gap fit - cells (2.0)
inline constexpr const char* kAttrWithinTolerance = "within_tolerance";      // 1 if max_error_check <= tolerance
inline constexpr const char* kAttrFitTolerance = "tolerance";                // rad/m, fit.tolerance
inline constexpr const char* kAttrValueAtZero = "value_at_zero";             // rad/m, f(0) (0 for conservative fits)
inline constexpr const char* kAttrEquilibriumWeight = "equilibrium_weight";  // fit.equilibrium_weight (2.1)

/// Sweep files (format pullbounds-sweep).
inline constexpr const char* kAttrCheckFactor = "check_factor";
inline constexpr const char* kAttrTaskCount = "task_count";
inline constexpr const char* kRhoDense = "rho_dense";  // (D,)
inline constexpr const char* kTasks = "tasks";         // group of task_NNNNN
inline constexpr const char* kTaskPrefix = "task_";
inline constexpr const char* kAttrEvaluations = "evaluations";            // LP solves of the point bounds
inline constexpr const char* kAttrCellEvaluations = "cell_evaluations";  // LP solves of the cells
inline constexpr const char* kAttrOuterEvaluations = "outer_evaluations";  // certificates of the outer cells

/// The group name of contact k: kContactPrefix and three digits (contact_007).
inline std::string contact_group(size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%03zu", kContactPrefix, k);
  return buf;
}

}  // namespace pullbounds::schema
PULLBOUNDS_PUBLIC_END
