#pragma once
// Polygon sanity checks backed by CGAL's exact predicates (this is one of the
// few translation units that include CGAL).

#include "geometry/polygon.h"

#include <string>

namespace pullbounds::geometry {

// True when the polygon has >= 3 vertices, no repeated vertex and no two
// edges that meet except consecutive ones at their shared vertex.
bool is_simple(const Polygon& polygon);

// The first rule a support polygon breaks, or "" when it is fine: at least 3
// vertices, finite coordinates within limits::kMaxCoordinate, simple, and a
// non-zero area. (Either orientation is accepted; callers make it CCW.)
std::string polygon_rule_violation(const Polygon& polygon);

}  // namespace pullbounds::geometry
