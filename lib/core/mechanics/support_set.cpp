#include "mechanics/support_set.h"
#include "pullbounds/angles.h"

#include "geometry/discretize.h"
#include "geometry/shapes.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace pullbounds::mechanics {

ContactFrame contact_frame(const Vec2& contact, const Vec2& cop, double rho) {
  const Vec2 r = cop - contact;
  assert(r.norm() > 0 && "CoP must differ from the contact");
  // Rotate so that r points at angle rho - pi/2.
  const double angle = (rho - kPi / 2) - std::atan2(r.y(), r.x());
  return ContactFrame{contact, std::cos(angle), std::sin(angle)};
}

double peshkin_radius(const Region& outline, const Vec2& cop) {
  double r = 0.0;
  for (const auto& p : outline)
    for (const Vec2& v : p.vertices) r = std::max(r, (v - cop).norm());
  return r;
}

SupportSet make_support_set(const std::vector<Vec2>& support, const Region& outline,
                            const Vec2& contact, const Vec2& cop, const BoundClass& bound_class,
                            const PeshkinDisc& disc) {
  if (const std::string broken = class_rule_violation(bound_class, support.size()); !broken.empty())
    throw std::invalid_argument("class " + bound_class.to_string() + ": " + broken);
  SupportSet set;
  set.contact = contact;
  set.cop = cop;
  set.bound_class = bound_class;
  set.cor_region = outline;
  switch (bound_class.kind) {
    case ClassKind::Exact:
      set.points = support;
      break;
    case ClassKind::Fraction:
      set.points = support;
      set.mass_cap = 1.0 / (bound_class.fraction * static_cast<double>(support.size()));
      break;
    case ClassKind::Peshkin: {
      const Polygon circle = geometry::regular_polygon(disc.vertices, peshkin_radius(outline, cop), cop);
      set.points = geometry::discretize_support(Region{circle}, disc.grid_spacing);
      set.points.insert(set.points.end(), support.begin(), support.end());
      set.cor_region.insert(set.cor_region.begin(), circle);
      break;
    }
  }
  return set;
}

}  // namespace pullbounds::mechanics
