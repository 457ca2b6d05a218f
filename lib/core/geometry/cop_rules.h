#pragma once
// The centre-of-pressure rules, stated once for every way an object enters
// pullbounds (YAML configs, the online API, the Python module): the
// press-pull CoP of docs/theory.md §8 and what makes a CoP usable for a contact.

#include "geometry/polygon.h"

#include <string>
#include <vector>

namespace pullbounds::geometry {

// docs/theory.md §8: a finger pressing with weight w at the contact on a uniform plate:
// CoP = (1 - w) centroid + w contact.
inline Vec2 press_pull_cop(const Vec2& centroid, const Vec2& contact, double weight) {
  return (1.0 - weight) * centroid + weight * contact;
}

// The weight rule: w in [0, 1) (w = 1 would put the CoP at the contact).
inline bool press_pull_weight_ok(double weight) { return weight >= 0.0 && weight < 1.0; }
inline constexpr const char* kPressPullWeightRule = "must lie in [0, 1)";

// Empty when `cop` is usable for `contact`: inside the support's convex hull
// `hull` (slack limits::kGeometrySlack; docs/theory.md §3: otherwise no distribution
// has it) and not at the contact (limits::kMinCopDistance; rho is undefined
// there). Otherwise the rule it breaks, as text.
std::string cop_rule_violation(const std::vector<Vec2>& hull, const Vec2& cop, const Vec2& contact);

}  // namespace pullbounds::geometry
