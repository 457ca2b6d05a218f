#include "geometry/polygon_validity.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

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

}  // namespace pullbounds::geometry
