#pragma once
// The orientation test both runtime geometry files use (internal): twice the
// signed area of triangle (o, a, b), > 0 when a -> b turns left around o.

#include "pullbounds/point.h"

namespace pullbounds::plane {

inline double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

}  // namespace pullbounds::plane
