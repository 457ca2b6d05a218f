#include "outer/outer_cells.h"
#include "pullbounds/angles.h"

#include "geometry/shapes.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pullbounds::mechanics {

namespace {
// One Sutherland-Hodgman pass: keep the side where sign * (coordinate axis - bound) <= 0.
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& ring, int axis, double bound, double sign) {
  std::vector<Vec2> out;
  const size_t n = ring.size();
  if (n == 0) return out;
  out.reserve(n + 4);
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % n];
    const double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
      const double t = da / (da - db);
      Vec2 q = a + t * (b - a);
      q[axis] = bound;
      out.push_back(q);
    }
  }
  return out;
}

double ring_area(const std::vector<Vec2>& ring) { return geometry::signed_area(geometry::Polygon{ring}); }
}  // namespace

std::vector<Vec2> square_clip(const std::vector<Vec2>& input, const Vec2& centre, double side) {
  const double half = 0.5 * side;
  std::vector<Vec2> ring = clip_half_plane(input, 0, centre.x() + half, 1.0);
  ring = clip_half_plane(ring, 0, centre.x() - half, -1.0);
  ring = clip_half_plane(ring, 1, centre.y() + half, 1.0);
  ring = clip_half_plane(ring, 1, centre.y() - half, -1.0);
  return ring;
}

double square_clip_area(const geometry::Polygon& polygon, const Vec2& centre, double side) {
  return std::max(0.0, ring_area(square_clip(polygon.vertices, centre, side)));
}

OuterSet make_outer_set(const Region& outline, double h, const Vec2& contact, const Vec2& cop,
                        const BoundClass& bound_class, const PeshkinDisc& disc) {
  if (!(h > 0.0) || !std::isfinite(h)) throw std::invalid_argument("outer cells: grid spacing must be positive");
  OuterSet set;
  set.contact = contact;
  set.cop = cop;
  set.bound_class = bound_class;
  Region region = outline;
  if (bound_class.kind == ClassKind::Peshkin) {
    h = disc.grid_spacing;
    const double r = peshkin_radius(outline, cop) / std::cos(kPi / disc.vertices);
    region = Region{geometry::regular_polygon(disc.vertices, r, cop)};
  }
  set.side = h;
  const geometry::Bounds box = geometry::bounding_box(region);
  const double xmin = box.lo.x(), xmax = box.hi.x(), ymin = box.lo.y(), ymax = box.hi.y();
  const double i0 = std::floor(xmin / h - 0.5), i1 = std::ceil(xmax / h + 0.5);
  const double j0 = std::floor(ymin / h - 0.5), j1 = std::ceil(ymax / h + 0.5);
  if ((i1 - i0 + 1) * (j1 - j0 + 1) > static_cast<double>(kMaxOuterCells))
    throw std::invalid_argument("outer cells: region / grid spacing gives more than " +
                                std::to_string(kMaxOuterCells) + " cells");
  std::vector<double> areas;
  for (double j = j0; j <= j1; j += 1.0)
    for (double i = i0; i <= i1; i += 1.0) {
      const Vec2 c(i * h, j * h);
      double a = 0.0;
      std::vector<Vec2> pieces;
      for (const auto& p : region) {
        const std::vector<Vec2> ring = square_clip(p.vertices, c, h);
        const double ra = ring_area(ring);
        if (ra > 0.0) {
          a += ra;
          pieces.insert(pieces.end(), ring.begin(), ring.end());
        }
      }
      if (a > 0.0) {
        std::vector<Vec2> hull = geometry::convex_hull(pieces);
        // Clip-point round-off can leave the hull a hair outside the square;
        // more than kMaxHullVertices vertices (curved outlines cut finely)
        // fall back to the hull's bounding box, which contains it.
        if (hull.size() > kMaxHullVertices || hull.size() < 3) {
          const geometry::Bounds b = geometry::bounding_box(pieces);
          hull = {b.lo, {b.hi.x(), b.lo.y()}, b.hi, {b.lo.x(), b.hi.y()}};
        }
        set.centres.push_back(c);
        areas.push_back(a);
        set.hull_points.insert(set.hull_points.end(), hull.begin(), hull.end());
        set.hull_offsets.push_back(set.hull_points.size());
      }
    }
  set.region_area = geometry::area(region);
  const double inf = std::numeric_limits<double>::infinity();
  set.caps.assign(set.centres.size(), inf);
  if (bound_class.kind == ClassKind::Fraction)
    for (size_t i = 0; i < areas.size(); ++i) set.caps[i] = areas[i] / (bound_class.fraction * set.region_area);
  return set;
}

}  // namespace pullbounds::mechanics
