#pragma once
// What one bound computation needs about an (object, contact, class) triple,
// in the body frame, independent of rho: the support points, the region the
// rotation centre is tested against (docs/theory.md §3, COR-inside rule), contact, CoP
// and the per-point mass cap U of class K_f.

#include "geometry/polygon.h"
#include "mechanics/bound_class.h"

#include <limits>
#include <vector>

namespace pullbounds::mechanics {

using geometry::Polygon;
using geometry::Region;
using geometry::Vec2;

struct SupportSet {
  std::vector<Vec2> points;  // body frame, metres
  Region cor_region;         // COR inside this region => add the two COR points
  Vec2 contact = Vec2::Zero();
  Vec2 cop = Vec2::Zero();
  double mass_cap = std::numeric_limits<double>::infinity();  // U; inf = no cap
  BoundClass bound_class;
};

// The contact frame at deviation rho (docs/theory.md §2): contact at the origin, pull
// along +y, CoP at d (sin rho, -cos rho). Maps body points to frame points.
struct ContactFrame {
  Vec2 origin;       // the contact, body frame
  double cos_angle;  // rotation body -> frame
  double sin_angle;
  Vec2 to_frame(const Vec2& body) const {
    const Vec2 r = body - origin;
    return {cos_angle * r.x() - sin_angle * r.y(), sin_angle * r.x() + cos_angle * r.y()};
  }
  Vec2 to_body(const Vec2& frame) const {
    return origin + Vec2(cos_angle * frame.x() + sin_angle * frame.y(),
                         -sin_angle * frame.x() + cos_angle * frame.y());
  }
};

// Requires cop != contact (asserted; configs reject it).
ContactFrame contact_frame(const Vec2& contact, const Vec2& cop, double rho);

// Peshkin disc parameters (docs/theory.md §3 and 8).
struct PeshkinDisc {
  int vertices = 100;          // the disc outline is this regular polygon
  double grid_spacing = 0.005; // metres
};

// Assembles the support set of a class. `support` are the object's own
// discretised points, `outline` its region. Fraction f: U = 1 / (f N) with
// N = support.size(). Peshkin: the disc centred at the CoP through the
// outline point farthest from it, discretised (grid + outline), plus the
// object's own points, with the COR region = disc and object. Throws
// std::invalid_argument "class C: RULE" where the class rule fails
// (class_rule_violation, bound_class.h).
SupportSet make_support_set(const std::vector<Vec2>& support, const Region& outline,
                            const Vec2& contact, const Vec2& cop, const BoundClass& bound_class,
                            const PeshkinDisc& disc);

// Radius of the Peshkin disc: the largest distance from `cop` to the outline.
double peshkin_radius(const Region& outline, const Vec2& cop);

}  // namespace pullbounds::mechanics
