#pragma once
// A scene file for the planners (pullbounds/scene.h):
//
//   obstacles:                 # required: solid polygons, world frame, m
//     - [[0.40, 0.00], [0.45, 0.00], [0.45, 0.40], [0.40, 0.40]]
//   finger_radius: 0.005       # optional, m (default 0)
//   workspace: [0.91, 0.61]    # optional, m: [0, W] x [0, H]
//
// Every failure is a ConfigError "FILE:LINE: key = value: rule": unknown
// keys, non-numbers, a polygon that is not simple or has zero area (CGAL's
// exact predicates, geometry/polygon_validity.h), anything beyond
// Scene::validate's limits. A file over 16 MiB is refused unread.

#include "pullbounds/scene.h"

#include <string>

namespace pullbounds::config {

Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& text, const std::string& path);

}  // namespace pullbounds::config
