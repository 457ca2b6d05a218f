#pragma once
// Polygon sanity checks backed by CGAL's exact predicates (this is one of the
// few translation units that include CGAL).

#include "geometry/polygon.h"

namespace pullbounds::geometry {

// True when the polygon has >= 3 vertices, no repeated vertex and no two
// edges that meet except consecutive ones at their shared vertex.
bool is_simple(const Polygon& polygon);

}  // namespace pullbounds::geometry
