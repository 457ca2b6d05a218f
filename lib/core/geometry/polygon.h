#pragma once
// Planar polygons in the body frame (metres). Vertices counter-clockwise, the
// closing vertex not repeated. Support regions are unions of such polygons
// (one for a plate, one per foot for an n-pod).

#include <Eigen/Core>

#include <vector>

namespace pullbounds::geometry {

using Vec2 = Eigen::Vector2d;

struct Polygon {
  std::vector<Vec2> vertices;
};

using Region = std::vector<Polygon>;  // disjoint polygons whose union is the support

// Axis-aligned bounding box of points (of a region's vertices); lo = +inf,
// hi = -inf when there are none.
struct Bounds {
  Vec2 lo, hi;
  Vec2 centre() const { return 0.5 * (lo + hi); }
  Vec2 size() const { return hi - lo; }
};
Bounds bounding_box(const Vec2* first, const Vec2* last);
Bounds bounding_box(const std::vector<Vec2>& points);
Bounds bounding_box(const Region& region);

// Shoelace area, positive for counter-clockwise vertices.
double signed_area(const Polygon& polygon);
double perimeter(const Polygon& polygon);

// Area centroid of a polygon and of a union of disjoint polygons.
Vec2 area_centroid(const Polygon& polygon);
Vec2 area_centroid(const Region& region);
double area(const Region& region);

// Strict interior test by the crossing rule; points on an edge may go either
// way (callers add the outline separately).
bool contains(const Polygon& polygon, const Vec2& point);
bool contains(const Region& region, const Vec2& point);

// Inside, or within `slack` metres of an outline (contacts sit on outlines).
bool on_or_inside(const Region& region, const Vec2& point, double slack);
// Distance from `point` to the boundary segment set of `polygon`.
double distance_to_boundary(const Polygon& polygon, const Vec2& point);

// The point at arc length s (taken modulo the perimeter) along the outline,
// starting at vertex 0 and walking counter-clockwise.
Vec2 point_at_arc_length(const Polygon& polygon, double s);

// Reverses a clockwise polygon so that it is counter-clockwise.
Polygon counter_clockwise(Polygon polygon);

// Convex hull (counter-clockwise, Andrew's monotone chain) of a point set.
std::vector<Vec2> convex_hull(std::vector<Vec2> points);
// True when `point` lies in the closed convex polygon `hull` (counter-clockwise),
// allowing `tolerance` metres outside.
bool in_convex_polygon(const std::vector<Vec2>& hull, const Vec2& point, double tolerance);

}  // namespace pullbounds::geometry
