#pragma once
// Random test cases shared by the solver tests: seeded polygons (convex and
// star-shaped non-convex), contacts on and inside the outline, CoPs inside,
// random rho. Deterministic in the seed.

#include "geometry/polygon.h"
#include "geometry/random.h"
#include "mechanics/support_set.h"

#include <vector>

namespace pullbounds::testing {

struct RandomCase {
  geometry::Region outline;
  std::vector<geometry::Vec2> support;
  geometry::Vec2 contact;
  geometry::Vec2 cop;
  double rho;
  double grid_spacing;
};

// A star-shaped polygon (radii drawn in [0.5, 1] * size at sorted angles);
// convex when `convex` (radii equal: a random inscribed polygon).
geometry::Polygon random_polygon(geometry::Random& rng, bool convex, double size);

// A case with roughly `target_points` support points.
RandomCase random_case(uint64_t seed, int target_points);

mechanics::SupportSet support_set(const RandomCase& c, const mechanics::BoundClass& bc);
// The public example of docs/theory.md §4.3: MIT rect1 (90 mm square), grid
// `grid_spacing`, contact (-0.009, -0.045) near its edge, press-pull CoP at
// `weight` of the way from the centroid to it; the COR carries mass there.
mechanics::SupportSet square_near_contact(double weight, const mechanics::BoundClass& bc,
                                          double grid_spacing = 0.004, const mechanics::PeshkinDisc& disc = {});
// s with every length times k (points, COR region, contact, CoP): the same
// problem in other units, its omegas divided by k.
mechanics::SupportSet scaled(const mechanics::SupportSet& s, double k);

}  // namespace pullbounds::testing
