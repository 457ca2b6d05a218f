#include "support/random_cases.h"

#include "geometry/cop_rules.h"
#include "geometry/discretize.h"
#include "geometry/polygon_validity.h"
#include "geometry/shapes.h"

#include <algorithm>
#include <cmath>

namespace pullbounds::testing {

geometry::Polygon random_polygon(geometry::Random& rng, bool convex, double size) {
  for (;;) {
    const int n = 3 + rng.index(8);
    std::vector<double> angles;
    for (int i = 0; i < n; ++i) angles.push_back(rng.uniform(0, 2 * M_PI));
    std::sort(angles.begin(), angles.end());
    geometry::Polygon p;
    for (double a : angles) {
      const double r = convex ? size : size * rng.uniform(0.5, 1.0);
      p.vertices.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    if (std::abs(geometry::signed_area(p)) > 0.2 * size * size && geometry::is_simple(p)) return p;
  }
}

RandomCase random_case(uint64_t seed, int target_points) {
  geometry::Random rng(seed);
  RandomCase c;
  const double size = rng.uniform(0.03, 0.08);
  c.outline = {random_polygon(rng, rng.uniform() < 0.5, size)};
  const double area = geometry::area(c.outline);
  c.grid_spacing = std::sqrt(area / target_points);
  c.support = geometry::discretize_support(c.outline, c.grid_spacing);
  // Contact: on the outline (arc length) or a random interior support point.
  if (rng.uniform() < 0.6) {
    c.contact = geometry::point_at_arc_length(c.outline[0], rng.uniform(0, geometry::perimeter(c.outline[0])));
  } else {
    c.contact = c.support[static_cast<size_t>(rng.index(static_cast<int>(c.support.size())))];
  }
  // CoP: a random convex combination leaning to the centroid (inside the hull).
  const geometry::Vec2 centroid = geometry::area_centroid(c.outline);
  const geometry::Vec2 other = c.support[static_cast<size_t>(rng.index(static_cast<int>(c.support.size())))];
  const double t = rng.uniform(0.0, 0.6);
  c.cop = (1 - t) * centroid + t * other;
  if ((c.cop - c.contact).norm() < 0.1 * size) c.cop = 0.5 * (centroid + c.contact) + 0.2 * size * geometry::Vec2(1, 0);
  if (!geometry::contains(c.outline, c.cop)) c.cop = centroid;
  if ((c.cop - c.contact).norm() < 1e-3) c.contact = geometry::point_at_arc_length(c.outline[0], 0.0);
  c.rho = rng.uniform(-M_PI, M_PI);
  return c;
}

mechanics::SupportSet support_set(const RandomCase& c, const mechanics::BoundClass& bc) {
  mechanics::PeshkinDisc disc;
  disc.vertices = 32;
  disc.grid_spacing = 2.0 * c.grid_spacing;
  return mechanics::make_support_set(c.support, c.outline, c.contact, c.cop, bc, disc);
}

mechanics::SupportSet scaled(const mechanics::SupportSet& s0, double k) {
  mechanics::SupportSet s = s0;
  for (auto& p : s.points) p *= k;
  for (auto& poly : s.cor_region)
    for (auto& q : poly.vertices) q *= k;
  s.contact *= k;
  s.cop *= k;
  return s;
}

mechanics::SupportSet square_near_contact(double weight, const mechanics::BoundClass& bc, double grid_spacing,
                                          const mechanics::PeshkinDisc& disc) {
  const geometry::Region r{geometry::rectangle(0.09, 0.09)};
  const geometry::Vec2 contact(-0.009, -0.045);
  const geometry::Vec2 cop = geometry::press_pull_cop(geometry::area_centroid(r), contact, weight);
  return mechanics::make_support_set(geometry::discretize_support(r, grid_spacing), r, contact, cop, bc, disc);
}

}  // namespace pullbounds::testing
