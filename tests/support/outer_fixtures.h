#pragma once
// Shared by the outer-bound tests: the three classes, a random case scaled
// to a size, its outer and inner (discrete, grid h / refine) sets, and the
// rotation rate of a uniform measure by bisection of its mean moment.

#include "geometry/discretize.h"
#include "mechanics/moment.h"
#include "mechanics/support_set.h"
#include "outer/outer_cells.h"
#include "support/random_cases.h"
#include "support/solver_test_names.h"

#include <cmath>
#include <vector>

namespace pullbounds::testing::outer_fixtures {

inline const BoundClass kExact{ClassKind::Exact, 1.0};

inline const BoundClass kHalf{ClassKind::Fraction, 0.5};

inline const BoundClass kPeshkin{ClassKind::Peshkin, 1.0};

inline pm::PeshkinDisc disc_for(double h) {
  pm::PeshkinDisc d;
  d.vertices = 32;
  d.grid_spacing = 2.0 * h;
  return d;
}

struct Object {
  pg::Region outline;
  pg::Vec2 contact, cop;
  double h;
};

inline Object scaled(const pt::RandomCase& c, double s) {
  Object o{c.outline, c.contact * s, c.cop * s, c.grid_spacing * s};
  for (auto& p : o.outline)
    for (auto& v : p.vertices) v *= s;
  return o;
}

inline pm::OuterSet outer_set(const Object& o, const BoundClass& bc) {
  return pm::make_outer_set(o.outline, o.h, o.contact, o.cop, bc, disc_for(o.h));
}

// The inner (discrete) problem of docs/theory.md §3 on grid h / refine.
inline pm::SupportSet inner_set(const Object& o, const BoundClass& bc, int refine) {
  const double h = o.h / refine;
  return pm::make_support_set(pg::discretize_support(o.outline, h), o.outline, o.contact, o.cop, bc, disc_for(h));
}

// The rotation rate (rad/m) of the uniform measure on `points` (body frame,
// its CoP `cop`) pulled at `contact` at deviation rho: the root of its mean
// moment, which is non-increasing in omega, bisected on [-bound, bound] until
// the bracket is below rel (1 + |lower end|).
inline double uniform_rate(const std::vector<pg::Vec2>& points, const pg::Vec2& contact, const pg::Vec2& cop, double rho,
                    double bound, double rel) {
  const pm::ContactFrame frame = pm::contact_frame(contact, cop, rho);
  std::vector<pg::Vec2> x;
  for (const auto& p : points) x.push_back(frame.to_frame(p));
  auto moment = [&](double omega) {
    double m = 0.0;
    for (const auto& p : x) m += pm::moment(p.x(), p.y(), omega).g;
    return m / static_cast<double>(x.size());
  };
  double lo = -bound, hi = bound;
  for (int it = 0; it < 200 && hi - lo > rel * (1 + std::abs(lo)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (moment(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace pullbounds::testing::outer_fixtures
