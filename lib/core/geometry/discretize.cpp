#include "geometry/discretize.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace pullbounds::geometry {

std::vector<Vec2> discretize_outline(const Polygon& polygon, double h) {
  assert(h > 0 && "grid spacing must be positive");
  std::vector<Vec2> out;
  const auto& v = polygon.vertices;
  for (size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    const int parts = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h)));
    for (int k = 0; k < parts; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / parts));
  }
  return out;
}

std::vector<Vec2> discretize_interior_grid(const Region& region, double h) {
  assert(h > 0 && "grid spacing must be positive");
  const Bounds box = bounding_box(region);
  const double xmin = box.lo.x(), xmax = box.hi.x(), ymin = box.lo.y(), ymax = box.hi.y();
  std::vector<Vec2> out;
  const long i0 = static_cast<long>(std::floor(xmin / h)), i1 = static_cast<long>(std::ceil(xmax / h));
  const long j0 = static_cast<long>(std::floor(ymin / h)), j1 = static_cast<long>(std::ceil(ymax / h));
  for (long j = j0; j <= j1; ++j)
    for (long i = i0; i <= i1; ++i) {
      const Vec2 q(static_cast<double>(i) * h, static_cast<double>(j) * h);
      if (contains(region, q)) out.push_back(q);
    }
  return out;
}

std::vector<Vec2> discretize_support(const Region& region, double h) {
  std::vector<Vec2> out;
  for (const auto& p : region) {
    auto outline = discretize_outline(p, h);
    out.insert(out.end(), outline.begin(), outline.end());
  }
  auto grid = discretize_interior_grid(region, h);
  out.insert(out.end(), grid.begin(), grid.end());
  return out;
}

}  // namespace pullbounds::geometry
