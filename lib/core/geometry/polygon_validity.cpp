#include "geometry/polygon_validity.h"

#include "geometry/limits.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <cmath>
#include <vector>

namespace pullbounds::geometry {

bool is_simple(const Polygon& polygon) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  if (polygon.vertices.size() < 3) return false;
  std::vector<Kernel::Point_2> pts;
  pts.reserve(polygon.vertices.size());
  for (const Vec2& v : polygon.vertices) pts.emplace_back(v.x(), v.y());
  return CGAL::is_simple_2(pts.begin(), pts.end(), Kernel());
}

std::string polygon_rule_violation(const Polygon& polygon) {
  if (polygon.vertices.size() < 3) return "a polygon needs at least 3 vertices";
  for (const Vec2& v : polygon.vertices)
    if (!(std::abs(v.x()) <= limits::kMaxCoordinate && std::abs(v.y()) <= limits::kMaxCoordinate))
      return "a vertex lies beyond 100 m of the body origin (or is not finite): coordinates must be in [-100, 100] m";
  if (!is_simple(polygon)) return "polygon is not simple (edges cross or vertices repeat)";
  if (std::abs(signed_area(polygon)) <= 0) return "polygon has zero area";
  return "";
}

}  // namespace pullbounds::geometry
