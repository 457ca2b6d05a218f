#include "geometry/cop_rules.h"

#include "geometry/limits.h"

namespace pullbounds::geometry {

std::string cop_rule_violation(const std::vector<Vec2>& hull, const Vec2& cop, const Vec2& contact) {
  if (!in_convex_polygon(hull, cop, limits::kGeometrySlack)) return "lies outside the support's convex hull";
  if ((cop - contact).norm() < limits::kMinCopDistance) return "coincides with the contact (rho undefined)";
  return {};
}

}  // namespace pullbounds::geometry
