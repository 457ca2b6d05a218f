#pragma once
// Discretisation of a support region (docs/theory.md §3): grid points at integer
// multiples of h in the body frame strictly inside the region, plus every
// outline edge split into ceil(length / h) equal parts with its start vertex
// included. Order: outline points polygon by polygon, then grid points in
// row-major order (y, then x) — deterministic for a given region and h.

#include "geometry/polygon.h"

namespace pullbounds::geometry {

std::vector<Vec2> discretize_outline(const Polygon& polygon, double h);
std::vector<Vec2> discretize_interior_grid(const Region& region, double h);
std::vector<Vec2> discretize_support(const Region& region, double h);

}  // namespace pullbounds::geometry
