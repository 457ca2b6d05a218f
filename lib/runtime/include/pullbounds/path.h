#pragma once
/// \file
/// A pulling path: the contact moves along straight segments (docs/theory.md §5, §7).
/// Each segment has a length d >= 0 (metres) and a world heading phi (radians,
/// counter-clockwise from the world x axis). Headings are not wrapped.

#include "pullbounds/point.h"
#include "pullbounds/visibility.h"

#include <string>
#include <vector>

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct Segment {
  double length = 0;   ///< d, m
  double heading = 0;  ///< phi, rad
};

/// A contact's position, world frame, m: the API's one point type.
using ContactPoint = Point2;

/// The segments joining consecutive polyline vertices. A zero-length step
/// keeps the previous heading (the bounds do not move over it).
std::vector<Segment> segments_from_polyline(const std::vector<ContactPoint>& vertices);

/// Limits of a path file: the simulator and the propagation integrate every
/// segment, so the work is bounded by the total length, and a heading is an
/// angle (2 pi periodic) that has no business being astronomically large.
struct PathLimits {
  static constexpr double kMaxSegmentLength = 100.0;  ///< m
  static constexpr double kMaxTotalLength = 10000.0;  ///< m
  static constexpr double kMaxAbsHeading = 1000.0;    ///< rad
  static constexpr size_t kMaxSegments = 1000000;
  static constexpr size_t kMaxLineLength = 4096;      ///< characters
};

/// The rule segment (d, phi) breaks, given the path length before it, or an
/// empty rule: d and phi finite, 0 <= d <= kMaxSegmentLength, |phi| <=
/// kMaxAbsHeading, total <= kMaxTotalLength. `field` is "d", "phi" or "path".
struct PathRuleViolation {
  std::string field, rule;
  bool ok() const { return rule.empty(); }
};
PathRuleViolation check_segment(double d, double phi, double length_before);

/// Reads PATH.csv: one segment per line, "d,phi" (m, rad). Blank lines and
/// lines starting with '#' are skipped; an optional header "d,phi" is allowed.
/// Throws std::runtime_error "FILE:LINE: rule" on anything else (non-numbers,
/// wrong column count, d < 0, non-finite values, anything beyond PathLimits)
/// and on an empty path.
std::vector<Segment> read_path_csv(const std::string& path);

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
