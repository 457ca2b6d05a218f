#pragma once
/// \file
/// Dubins paths: the shortest curve of bounded curvature (turning radius r)
/// between two oriented points in the plane, among the six words LSL, RSR,
/// LSR, RSL, RLR, LRL (L: left arc, R: right arc, S: straight). Formulas after
/// Shkel & Lumelsky (2001) in the frame where the start is at the origin and
/// the goal on the +x axis. Headings in radians (CCW from +x), lengths in m.

#include <array>
#include <optional>
#include <string>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct Pose2 {
  double x = 0, y = 0, heading = 0;
};

struct DubinsPath {
  enum class Word { LSL, RSR, LSR, RSL, RLR, LRL };
  Word word = Word::LSL;
  Pose2 start;
  double radius = 0;
  std::array<double, 3> lengths{};  ///< metres, each segment of the word
  double length() const { return lengths[0] + lengths[1] + lengths[2]; }
  /// The pose after arc length s in [0, length()] (clamped).
  Pose2 at(double s) const;
  std::string word_name() const;
};

/// The six candidates that exist (RLR / LRL need the points close enough).
std::vector<DubinsPath> dubins_candidates(const Pose2& start, const Pose2& goal, double radius);
/// The shortest of them; throws std::invalid_argument if radius <= 0.
DubinsPath shortest_dubins(const Pose2& start, const Pose2& goal, double radius);

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
