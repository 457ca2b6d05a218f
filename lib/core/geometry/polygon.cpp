#include "geometry/polygon.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace pullbounds::geometry {
namespace {
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

Bounds bounding_box(const Vec2* first, const Vec2* last) {
  Bounds b{Vec2::Constant(INFINITY), Vec2::Constant(-INFINITY)};
  for (; first != last; ++first) {
    b.lo = b.lo.cwiseMin(*first);
    b.hi = b.hi.cwiseMax(*first);
  }
  return b;
}

Bounds bounding_box(const std::vector<Vec2>& points) { return bounding_box(points.data(), points.data() + points.size()); }

Bounds bounding_box(const Region& region) {
  Bounds b{Vec2::Constant(INFINITY), Vec2::Constant(-INFINITY)};
  for (const auto& p : region) {
    const Bounds q = bounding_box(p.vertices);
    b.lo = b.lo.cwiseMin(q.lo);
    b.hi = b.hi.cwiseMax(q.hi);
  }
  return b;
}

double signed_area(const Polygon& polygon) {
  const auto& v = polygon.vertices;
  double twice = 0.0;
  for (size_t i = 0, n = v.size(); i < n; ++i) twice += cross(v[i], v[(i + 1) % n]);
  return 0.5 * twice;
}

double perimeter(const Polygon& polygon) {
  const auto& v = polygon.vertices;
  double length = 0.0;
  for (size_t i = 0, n = v.size(); i < n; ++i) length += (v[(i + 1) % n] - v[i]).norm();
  return length;
}

Vec2 area_centroid(const Polygon& polygon) {
  // C = 1/(6A) sum (v_i + v_{i+1}) cross(v_i, v_{i+1}); shifted to vertex 0 for accuracy.
  const auto& v = polygon.vertices;
  assert(v.size() >= 3 && "area_centroid needs a polygon");
  const Vec2 origin = v[0];
  Vec2 acc = Vec2::Zero();
  double twice_area = 0.0;
  for (size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2 a = v[i] - origin, b = v[(i + 1) % n] - origin;
    const double w = cross(a, b);
    twice_area += w;
    acc += (a + b) * w;
  }
  return origin + acc / (3.0 * twice_area);
}

double area(const Region& region) {
  double total = 0.0;
  for (const auto& p : region) total += std::abs(signed_area(p));
  return total;
}

Vec2 area_centroid(const Region& region) {
  Vec2 acc = Vec2::Zero();
  double total = 0.0;
  for (const auto& p : region) {
    const double a = std::abs(signed_area(p));
    acc += a * area_centroid(p);
    total += a;
  }
  return acc / total;
}

bool contains(const Polygon& polygon, const Vec2& point) {
  const auto& v = polygon.vertices;
  bool inside = false;
  for (size_t i = 0, n = v.size(), j = n - 1; i < n; j = i++) {
    const Vec2& a = v[i];
    const Vec2& b = v[j];
    if ((a.y() > point.y()) != (b.y() > point.y())) {
      const double x_cross = a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (point.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

bool contains(const Region& region, const Vec2& point) {
  return std::any_of(region.begin(), region.end(),
                     [&](const Polygon& p) { return contains(p, point); });
}

double distance_to_boundary(const Polygon& polygon, const Vec2& point) {
  const auto& v = polygon.vertices;
  double best = INFINITY;
  for (size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2 a = v[i], ab = v[(i + 1) % n] - a;
    const double t = std::clamp((point - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    best = std::min(best, (a + t * ab - point).norm());
  }
  return best;
}

Vec2 point_at_arc_length(const Polygon& polygon, double s) {
  const auto& v = polygon.vertices;
  const double total = perimeter(polygon);
  s = std::fmod(s, total);
  if (s < 0) s += total;
  for (size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    const double len = (b - a).norm();
    if (s <= len || i + 1 == n) return a + (b - a) * (len > 0 ? std::min(s / len, 1.0) : 0.0);
    s -= len;
  }
  return v.front();
}

Polygon counter_clockwise(Polygon polygon) {
  if (signed_area(polygon) < 0) std::reverse(polygon.vertices.begin(), polygon.vertices.end());
  return polygon;
}

std::vector<Vec2> convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

bool in_convex_polygon(const std::vector<Vec2>& hull, const Vec2& point, double tolerance) {
  if (hull.empty()) return false;
  if (hull.size() == 1) return (hull[0] - point).norm() <= tolerance;
  for (size_t i = 0, n = hull.size(); i < n; ++i) {
    const Vec2 a = hull[i], b = hull[(i + 1) % n];
    const Vec2 ab = b - a;
    const double len = ab.norm();
    if (len == 0) continue;
    if (cross(ab, point - a) / len < -tolerance) return false;
  }
  return true;
}

bool on_or_inside(const Region& region, const Vec2& point, double slack) {
  if (contains(region, point)) return true;
  for (const auto& polygon : region)
    if (distance_to_boundary(polygon, point) <= slack) return true;
  return false;
}

}  // namespace pullbounds::geometry
