#pragma once
/// \file
/// Where the object can be while it is pulled along one segment, over every
/// motion the guaranteed bounds allow, as a union of padded convex hulls; and
/// the clearance tests of a plan against a Scene (scene.h).
///
/// The object: the table's outline (polygons, body frame) held at contact c_k
/// with CoP b_k. With theta the world angle of contact -> CoP (docs/theory.md
/// §2) and the contact at w, a body point v is at
///
///   P(v; w, theta) = w + R(theta) q(v),   q(v) = R(-a_k) (v - c_k),
///   a_k = angle(b_k - c_k)   (the body rotation is psi = theta - a_k).
///
/// Over one segment the contact moves on the straight chord w(t) = (1 - t) w0
/// + t w1, t in [0, 1] (exact: it is commanded). theta lies in [l(s), u(s)]
/// (propagation.h), and on one segment
///
///   theta(s) in [min(l0, l1), max(u0, u1)] =: [lo, hi]   for every s,
///
/// where (l0, u0), (l1, u1) are the propagated bounds at its ends. Proof: phi
/// is constant on the segment, so the bounding ODE u' = A(u - phi + pi) is
/// scalar and autonomous and each of its solutions is monotone in s (it cannot
/// turn back without crossing a zero of A, where it would have to stop). The
/// solution ~u from u0 satisfies theta(s) <= ~u(s) (comparison) and
/// ~u(d) <= u1 (the propagation rounds outwards), so theta(s) <= max(u0, u1);
/// the same for l.
///
/// The cover. Let H = conv{q(v)} over the outline's vertices (the outline lies
/// in it), reach = max |q| (rounded up). Split [lo, hi] into m pieces [b_j,
/// b_j+1] with centres m_j. For theta in a piece, |R(theta) q - R(m_j) q| <=
/// |q| |theta - m_j| <= reach h_j, h_j = max(m_j - b_j, b_j+1 - m_j). Hence the
/// object over the segment with theta in that piece lies in
///
///   conv( (w0 + R(m_j) H) u (w1 + R(m_j) H) )  (+)  B(reach h_j + e),
///
/// a convex hull grown by a disc (PaddedHull), built in O(n) as the Minkowski
/// sum (w0 + R(m_j) H) (+) [0, w1 - w0] (the chain of R(m_j) H facing the
/// motion carried to w1, the rest left at w0), e covering the rounding of the
/// rotated vertices and of the hull (16 ulp of the coordinates involved). The
/// number of pieces makes reach h_j <= FootprintOptions::max_padding where
/// max_pieces allows; when a piece would need a padding of at least reach, or
/// hi - lo >= 2 pi, the one piece is the capsule conv(w0, w1) (+) B(reach).
///
/// Clearance. A PaddedHull (K, r) is clear of a closed polygon Q when
/// dist(K, Q) > r + margin, margin = Scene::clearance_margin (rounding of the
/// test: every distance it computes is a point-to-segment distance, whose
/// error is a few ulp of the coordinates; the crossing tests only decide
/// cases where that distance would be ~0 anyway). dist(K, Q) > t holds iff no
/// edge of K is within t of an edge of Q, no vertex of K lies in Q and no
/// vertex of Q lies in K. The finger over a segment is (conv(w0, w1), radius).
/// The object-against-obstacle test tries the capsule conv(w0, w1) (+)
/// B(reach + e) first (it holds every piece: |R(theta) q| <= reach), and
/// builds and tests the pieces only for obstacles the capsule may touch.
/// These tests are conservative: "clear" proves clearance at every point of
/// every segment, for every motion in the class; "touches" may be a false
/// alarm within the padding.

#include "pullbounds/point.h"
#include "pullbounds/propagation.h"
#include "pullbounds/scene.h"
#include "pullbounds/visibility.h"

#include <string>
#include <vector>

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

/// conv(points) (+) B(radius): points are a convex polygon's vertices, CCW
/// (1 point: a disc; 2: a capsule), world frame, m.
struct PaddedHull {
  std::vector<Point2> points;
  double radius = 0;
};

struct FootprintOptions {
  double max_padding = 0.002;  ///< m, the disc each piece is grown by (at most, where max_pieces allows)
  int max_pieces = 256;        ///< per segment
  /// Every broken rule as "FootprintOptions::field = value: rule" (empty: valid).
  std::vector<std::string> validate() const;
};

/// The object of one contact, ready to cover segments. Thread-safe (const).
class ObjectFootprint {
 public:
  /// outline: polygons, body frame (the table's ObjectEntry::outline);
  /// contact and cop: body frame. Throws std::invalid_argument for an empty
  /// outline, non-finite vertices or contact == cop.
  ObjectFootprint(const std::vector<Polygon2>& outline, const Point2& contact, const Point2& cop);

  double reach() const { return reach_; }                 ///< m, max distance of the outline from the contact
  const std::vector<Point2>& hull() const { return hull_; }  ///< H: CCW, contact frame (x axis to the CoP)

  /// The cover above of the segment w0 -> w1 with theta in [lo, hi] (rad,
  /// lo <= hi). Throws std::invalid_argument for invalid options or inputs.
  std::vector<PaddedHull> cover(const Point2& w0, const Point2& w1, double lo, double hi,
                                const FootprintOptions& options = {}) const;

  /// The capsule conv(w0, w1) (+) B(reach + e) (e: the cover's rounding
  /// padding): it holds the object at every orientation while the contact is
  /// on the chord w0 -> w1, so an obstacle clear of it is clear of the cover.
  PaddedHull capsule(const Point2& w0, const Point2& w1) const;

  /// The outline at one pose: contact at w, orientation theta (drawing, tests).
  std::vector<Polygon2> placed(const Point2& w, double theta) const;

 private:
  double rounding(const Point2& w0, const Point2& w1) const;  ///< e of the file comment, m
  std::vector<Polygon2> outline_q_;  ///< the outline in q coordinates
  std::vector<Point2> hull_;
  double reach_ = 0;
};

/// True when conv(h.points) (+) B(h.radius + margin) does not meet the closed
/// polygon q (see the file comment). q: >= 3 vertices, either orientation.
bool hull_clear_of(const PaddedHull& h, const Polygon2& q, double margin);

/// The verdict on a plan.
struct Clearance {
  bool clear = true;
  int segment = -1;       ///< first segment that touches (-1: none)
  int obstacle = -1;      ///< the obstacle it touches
  std::string what;       ///< "object" or "finger" ("" when clear)
  std::string message() const;
};

/// Checks every segment of a propagated plan: the cover of the object and the
/// finger's capsule against every obstacle. `bounds` as returned by
/// BoundPropagator::propagate for those segments (nodes[i], nodes[i+1] are
/// segment i's ends). With `covers`, the covers of every segment are returned
/// (the plan's swept footprints; one entry per segment, finger not included).
Clearance check_clearance(const Scene& scene, const ObjectFootprint& footprint, const BoundsAlongPath& bounds,
                          const FootprintOptions& options = {}, std::vector<std::vector<PaddedHull>>* covers = nullptr);

/// One segment: is the object (theta in [lo, hi]) and finger clear going w0 -> w1?
/// Returns the index of the first obstacle touched and sets *what, or -1.
int first_obstacle_touched(const Scene& scene, const ObjectFootprint& footprint, const Point2& w0, const Point2& w1,
                           double lo, double hi, const FootprintOptions& options = {}, std::string* what = nullptr);

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
