#pragma once
// Size and tolerance limits shared by every way an object enters pullbounds
// (YAML configs, the online API, the Python module), so that each rule is
// stated once. Checked before anything is allocated from them.

namespace pullbounds::geometry::limits {

// A CoP closer than this to the contact leaves rho undefined (m).
inline constexpr double kMinCopDistance = 1e-9;
// Slack of the "inside the convex hull" and "on the outline" tests (m).
inline constexpr double kGeometrySlack = 1e-9;
// Outline vertices lie within this of the body origin (m).
inline constexpr double kMaxCoordinate = 100.0;
// Grid spacing h (m).
inline constexpr double kMinGridSpacing = 1e-5;
inline constexpr double kMaxGridSpacing = 10.0;
// Support points one object (or one Peshkin disc) may have: one LP column
// each; the solvers' time and memory grow with it.
inline constexpr double kMaxSupportPoints = 200000;

}  // namespace pullbounds::geometry::limits
