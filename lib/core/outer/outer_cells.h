#pragma once
// The partition of a support region into grid cells that the outer bounds of
// the continuous object are built on (docs/theory.md §10), body frame, metres.
//
// Cells are the closed squares of side h centred at integer multiples of h
// (the grid of docs/theory.md §3) whose intersection with the region has positive area.
// They cover the region: a point of R (the closure of its interior) lies in
// one of the at most four closed squares around it, and one of those meets R
// in positive area. So any pressure measure mu on R splits into cell masses
// p_i = mu(C_i) (a point on a shared edge goes to any one square), each with
// its centre of mass in its closed square, sum p_i = 1.
//
// Classes on the continuum:
// - exact: every probability measure on R (atoms allowed): no cap.
// - fraction f: pressure density at most 1 / (f area(R)) (at least a share f
//   of R in contact), so p_i <= cap_i = area(C_i & R) / (f area(R)).
// - peshkin: every measure on the disc centred at the CoP through the
//   outline point farthest from it (docs/theory.md §3); its cells are those of the
//   regular polygon that circumscribes that disc (vertex radius R / cos(pi/n)),
//   which contains the true disc, on the Peshkin grid spacing. No cap.
// A cell's mass has its centre of mass in conv(C_i & R): the solvers place
// their columns at the vertices of that convex polygon (the square itself for
// interior cells), not at the square's corners, which can overhang the
// outline by up to h/2 and would cost O(h) instead of O(h^2).
// Note the discrete fraction class of docs/theory.md §3 (atoms at the N support points,
// each <= 1 / (f N)) is a different model of the same constraint, not a
// subset of the continuum class: see outer_solver.h.

#include "geometry/polygon.h"
#include "mechanics/bound_class.h"
#include "mechanics/support_set.h"

#include <vector>

namespace pullbounds::mechanics {

// At most this many cells (the sweep configs bound region size / h far below it).
inline constexpr size_t kMaxOuterCells = 4000000;
// conv(C_i & R) is a convex polygon inside a square: a clipped hull keeps at
// most this many vertices (extra near-collinear ones are merged into a
// containing polygon, see make_outer_set).
inline constexpr size_t kMaxHullVertices = 12;

struct OuterSet {
  std::vector<Vec2> centres;  // body frame, metres: square centres (multiples of h)
  // conv(C_i & R), counter-clockwise, body frame: vertices hull_points[hull_offsets[i] ..
  // hull_offsets[i + 1]) (at most kMaxHullVertices each).
  std::vector<size_t> hull_offsets{0};
  std::vector<Vec2> hull_points;
  std::vector<double> caps;   // p_i <= caps[i]; +inf = no cap
  double side = 0.0;          // h, metres
  Vec2 contact = Vec2::Zero();
  Vec2 cop = Vec2::Zero();
  BoundClass bound_class;
  double region_area = 0.0;   // area(R) (peshkin: of the circumscribed disc polygon), m^2
  bool capped() const { return bound_class.kind == ClassKind::Fraction; }
  size_t size() const { return centres.size(); }
};

// Area of polygon & the axis-aligned square [cx - s/2, cx + s/2] x [cy - s/2, cy + s/2]
// (Sutherland-Hodgman against the four half-planes: the clipped ring may have
// zero-width bridges for a non-convex polygon, which add no area).
double square_clip_area(const geometry::Polygon& polygon, const Vec2& centre, double side);
// The clipped ring itself (empty when the square misses the polygon).
std::vector<Vec2> square_clip(const std::vector<Vec2>& ring, const Vec2& centre, double side);

// Throws std::invalid_argument when h is not positive or the cell count would
// exceed kMaxOuterCells.
OuterSet make_outer_set(const Region& outline, double h, const Vec2& contact, const Vec2& cop,
                        const BoundClass& bound_class, const PeshkinDisc& disc);

}  // namespace pullbounds::mechanics
