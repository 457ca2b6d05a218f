#include "geometry/shapes.h"
#include "pullbounds/angles.h"

#include <cmath>

namespace pullbounds::geometry {

Polygon rectangle(double width, double height, const Vec2& centre) {
  const double hx = 0.5 * width, hy = 0.5 * height;
  return Polygon{{centre + Vec2(-hx, -hy), centre + Vec2(hx, -hy), centre + Vec2(hx, hy),
                  centre + Vec2(-hx, hy)}};
}

Polygon ellipse(double a, double b, int vertices, const Vec2& centre, double angle) {
  Polygon p;
  p.vertices.reserve(static_cast<size_t>(vertices));
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (int k = 0; k < vertices; ++k) {
    const double t = 2.0 * kPi * k / vertices;
    const double x = a * std::cos(t), y = b * std::sin(t);
    p.vertices.push_back(centre + Vec2(ca * x - sa * y, sa * x + ca * y));
  }
  return p;
}

Polygon regular_polygon(int sides, double circumradius, const Vec2& centre, double start_angle) {
  return ellipse(circumradius, circumradius, sides, centre, start_angle);
}

}  // namespace pullbounds::geometry
