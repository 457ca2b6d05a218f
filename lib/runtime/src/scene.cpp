#include "pullbounds/scene.h"

#include "pullbounds_internal/option_rules.h"
#include "pullbounds_internal/plane_geometry.h"

#include <cmath>
#include <limits>

namespace pullbounds {

namespace {

bool on_segment(const Point2& p, const Point2& a, const Point2& b) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Closed segments ab and cd meet (touching counts).
bool segments_meet(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  using plane::cross;
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && on_segment(a, c, d)) || (d2 == 0 && on_segment(b, c, d)) || (d3 == 0 && on_segment(c, a, b)) ||
         (d4 == 0 && on_segment(d, a, b));
}

// The first rule an obstacle polygon breaks, or "".
std::string polygon_rule(const Polygon2& q) {
  if (q.size() < 3) return "needs at least 3 vertices";
  if (q.size() > Scene::kMaxVertices) return "has more than " + std::to_string(Scene::kMaxVertices) + " vertices";
  for (const Point2& v : q)
    if (!(std::abs(v.x) <= Scene::kMaxCoordinate && std::abs(v.y) <= Scene::kMaxCoordinate))
      return "vertices must be finite and within 1e4 m";
  const size_t n = q.size();
  for (size_t i = 0; i < n; ++i)
    if (q[i].x == q[(i + 1) % n].x && q[i].y == q[(i + 1) % n].y) return "repeats a vertex";
  // Simple: edges i and k meet only when neighbours (at their shared vertex).
  // O(n^2): bounded by kMaxVertices per obstacle.
  for (size_t i = 0; i < n; ++i)
    for (size_t k = i + 2; k < n; ++k) {
      if (i == 0 && k == n - 1) continue;  // neighbours across the wrap
      if (segments_meet(q[i], q[(i + 1) % n], q[k], q[(k + 1) % n])) return "is not simple (edges cross or touch)";
    }
  double area2 = 0;
  for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++) area2 += q[j].x * q[i].y - q[i].x * q[j].y;
  if (!(std::abs(area2) > 0)) return "has zero area";
  return "";
}

}  // namespace

std::vector<std::string> Scene::validate() const {
  options::Rules r("Scene");
  r.check(obstacles.size() <= kMaxObstacles, "obstacles", std::to_string(obstacles.size()) + " polygons",
          "at most " + std::to_string(kMaxObstacles));
  if (obstacles.size() <= kMaxObstacles)
    for (size_t k = 0; k < obstacles.size(); ++k) {
      const std::string rule = polygon_rule(obstacles[k]);
      r.check(rule.empty(), "obstacles[" + std::to_string(k) + "]", std::to_string(obstacles[k].size()) + " vertices",
              rule);
    }
  r.check(finger_radius >= 0.0 && finger_radius <= kMaxFingerRadius, "finger_radius", finger_radius,
          "must be in [0, 1] m");
  if (workspace)
    r.check(workspace->width > 0 && workspace->height > 0 && workspace->width <= kMaxCoordinate &&
                workspace->height <= kMaxCoordinate,
            "workspace", std::to_string(workspace->width) + " x " + std::to_string(workspace->height),
            "sides must be in (0, 1e4] m");
  return r.take();
}

double Scene::clearance_margin(double largest_coordinate) {
  return 1e-9 + 64 * std::numeric_limits<double>::epsilon() * std::abs(largest_coordinate);
}

}  // namespace pullbounds
