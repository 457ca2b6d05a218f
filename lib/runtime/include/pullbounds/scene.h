#pragma once
/// \file
/// The world a plan must respect: the workspace rectangle the finger's path
/// stays in, solid polygonal obstacles the object and the finger must stay
/// clear of, and the finger's radius. World frame, metres.
///
/// Obstacles are closed regions (boundary and interior), each a simple polygon
/// in either orientation. A plan touches an obstacle when a point of the
/// object (at any pose its guaranteed bounds allow, swept_footprint.h) or of
/// the finger disc lies in it or closer to it than Scene::clearance_margin().

#include "pullbounds/point.h"
#include "pullbounds/visibility.h"

#include <optional>
#include <string>
#include <vector>

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

/// The robot's workspace: the rectangle [0, width] x [0, height] (m).
struct Workspace {
  double width = 0, height = 0;
  bool contains(double x, double y) const { return x >= 0.0 && y >= 0.0 && x <= width && y <= height; }
};

using Polygon2 = std::vector<Point2>;

struct Scene {
  std::optional<Workspace> workspace;  ///< the finger's path stays inside (as without obstacles)
  std::vector<Polygon2> obstacles;     ///< simple polygons, world frame, m
  double finger_radius = 0;            ///< m; the finger is a disc centred on the contact

  static constexpr size_t kMaxObstacles = 1000;
  static constexpr size_t kMaxVertices = 1000;  ///< per obstacle
  static constexpr double kMaxCoordinate = 1e4;  ///< m
  static constexpr double kMaxFingerRadius = 1.0;  ///< m

  /// Every broken rule as "Scene::field = value: rule" (empty: valid): at most
  /// kMaxObstacles obstacles of 3..kMaxVertices finite vertices within
  /// kMaxCoordinate, no two edges meeting except neighbours at their shared
  /// vertex (simple), non-zero area; finger radius in [0, kMaxFingerRadius];
  /// a workspace with positive sides.
  std::vector<std::string> validate() const;

  /// The distance every clearance test adds to its padding: it absorbs the
  /// rounding of the tests themselves (1e-9 m plus 64 ulp of the largest
  /// coordinate involved, see swept_footprint.h).
  static double clearance_margin(double largest_coordinate);
};

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
