#include "pullbounds/swept_footprint.h"
#include "pullbounds/angles.h"

#include "pullbounds_internal/option_rules.h"
#include "pullbounds_internal/plane_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

using plane::cross;

// Andrew's monotone chain: CCW, collinear points dropped. Rounding in the
// orientation tests can drop a point lying within a few ulp outside the
// returned hull; the cover's padding e includes that.
std::vector<Point2> convex_hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end(), [](const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; }),
          p.end());
  if (p.size() <= 2) return p;
  std::vector<Point2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// conv((w0 + P) u (w1 + P)) for a convex polygon P (CCW, >= 3 vertices, no
// repeated vertex): P (+) [w0, w1], built in O(n) without sorting. With
// d = w1 - w0 and f(p) = cross(d, p), let iR, iL be P's vertices of least and
// greatest f. Going CCW from iR to iL walks the chain of P that faces d (its
// outward normals n have n . d >= 0), which the sum carries at w1; from iL to
// iR the chain facing away, carried at w0; the two joins are edges parallel to
// d. Ties in f (an edge of P parallel to d) only add a collinear vertex. A
// near-tie misjudged by rounding (f's error is at most 2 ulp |d| |p|) leaves
// out a vertex within 2 ulp |p| of the returned polygon's boundary, inside the
// rounding padding e of cover(). Returns nothing when every f rounds to the
// same value (a motion below the resolution of P's coordinates).
std::vector<Point2> sum_with_segment(const std::vector<Point2>& p, const Point2& w0, const Point2& w1) {
  const size_t n = p.size();
  const double dx = w1.x - w0.x, dy = w1.y - w0.y;
  std::vector<Point2> out;
  if (dx == 0 && dy == 0) {
    out.reserve(n);
    for (const Point2& v : p) out.push_back({w0.x + v.x, w0.y + v.y});
    return out;
  }
  size_t lo = 0, hi = 0;
  double flo = dx * p[0].y - dy * p[0].x, fhi = flo;
  for (size_t i = 1; i < n; ++i) {
    const double f = dx * p[i].y - dy * p[i].x;
    if (f < flo) flo = f, lo = i;
    if (f > fhi) fhi = f, hi = i;
  }
  if (lo == hi) return out;  // every f equal: d underflows against P (the caller takes the general hull)
  out.reserve(n + 2);
  for (size_t i = lo;; i = (i + 1) % n) {
    out.push_back({w1.x + p[i].x, w1.y + p[i].y});
    if (i == hi) break;
  }
  for (size_t i = hi;; i = (i + 1) % n) {
    out.push_back({w0.x + p[i].x, w0.y + p[i].y});
    if (i == lo) break;
  }
  return out;
}

double point_segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

bool segments_cross(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

double segment_distance(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  if (segments_cross(a, b, c, d)) return 0.0;
  return std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                  std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
}

// Even-odd rule (boundary points may go either way: they are within 0 of an
// edge, which the edge test catches first).
bool inside_polygon(const Point2& p, const Polygon2& q) {
  bool in = false;
  for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++) {
    if ((q[i].y > p.y) != (q[j].y > p.y)) {
      const double x = q[j].x + (p.y - q[j].y) * (q[i].x - q[j].x) / (q[i].y - q[j].y);
      if (p.x < x) in = !in;
    }
  }
  return in;
}

bool inside_convex(const Point2& p, const std::vector<Point2>& h) {
  if (h.size() < 3) return false;  // no interior: the edge test covers it
  for (size_t i = 0; i < h.size(); ++i)
    if (cross(h[i], h[(i + 1) % h.size()], p) < 0) return false;
  return true;
}

double largest_coordinate(const std::vector<Point2>& p) {
  double m = 0;
  for (const Point2& v : p) m = std::max({m, std::abs(v.x), std::abs(v.y)});
  return m;
}

}  // namespace

std::vector<std::string> FootprintOptions::validate() const {
  options::Rules r("FootprintOptions");
  r.check(max_padding >= 1e-6 && max_padding <= 1e3, "max_padding", max_padding, "must be in [1e-6, 1e3] m");
  r.check(max_pieces >= 1 && max_pieces <= 65536, "max_pieces", max_pieces, "must be in 1..65536");
  return r.take();
}

ObjectFootprint::ObjectFootprint(const std::vector<Polygon2>& outline, const Point2& contact, const Point2& cop) {
  const double a = std::atan2(cop.y - contact.y, cop.x - contact.x);
  if (!(std::isfinite(a) && (cop.x != contact.x || cop.y != contact.y)))
    throw std::invalid_argument("ObjectFootprint: the CoP must differ from the contact (finite, body frame)");
  const double ca = std::cos(a), sa = std::sin(a);
  std::vector<Point2> all;
  for (const Polygon2& poly : outline) {
    if (poly.empty()) continue;
    Polygon2 q;
    for (const Point2& v : poly) {
      if (!(std::isfinite(v.x) && std::isfinite(v.y)))
        throw std::invalid_argument("ObjectFootprint: outline vertex not finite");
      const double rx = v.x - contact.x, ry = v.y - contact.y;
      q.push_back({ca * rx + sa * ry, -sa * rx + ca * ry});  // R(-a) r
      reach_ = std::max(reach_, std::hypot(q.back().x, q.back().y));
    }
    all.insert(all.end(), q.begin(), q.end());
    outline_q_.push_back(std::move(q));
  }
  if (all.empty()) throw std::invalid_argument("ObjectFootprint: the outline has no vertices");
  // Rounded up: |q| computed with a few ulp of error, and q itself carries the
  // rotation's rounding (placed() and cover() use the same q).
  reach_ *= 1.0 + 8 * kEps;
  hull_ = convex_hull(all);
}

std::vector<Polygon2> ObjectFootprint::placed(const Point2& w, double theta) const {
  const double c = std::cos(theta), s = std::sin(theta);
  std::vector<Polygon2> out;
  for (const Polygon2& poly : outline_q_) {
    Polygon2 p;
    for (const Point2& q : poly) p.push_back({w.x + c * q.x - s * q.y, w.y + s * q.x + c * q.y});
    out.push_back(std::move(p));
  }
  return out;
}

double ObjectFootprint::rounding(const Point2& w0, const Point2& w1) const {
  // Rounding of w + R(m) q and of the hull over it: 16 ulp of the largest
  // coordinate involved.
  const double scale = std::max({std::abs(w0.x), std::abs(w0.y), std::abs(w1.x), std::abs(w1.y)}) + reach_;
  return 16 * kEps * scale;
}

PaddedHull ObjectFootprint::capsule(const Point2& w0, const Point2& w1) const {
  return PaddedHull{w0.x == w1.x && w0.y == w1.y ? std::vector<Point2>{w0} : std::vector<Point2>{w0, w1},
                    reach_ + rounding(w0, w1)};
}

std::vector<PaddedHull> ObjectFootprint::cover(const Point2& w0, const Point2& w1, double lo, double hi,
                                               const FootprintOptions& o) const {
  if (const auto broken = o.validate(); !broken.empty()) throw std::invalid_argument(options::joined(broken));
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi && std::isfinite(w0.x) && std::isfinite(w0.y) &&
        std::isfinite(w1.x) && std::isfinite(w1.y)))
    throw std::invalid_argument("ObjectFootprint::cover: needs finite points and lo <= hi");
  const double e = rounding(w0, w1);
  const double width = hi - lo;
  if (width >= 2 * kPi) return {capsule(w0, w1)};
  int m = static_cast<int>(std::min<double>(o.max_pieces, std::max(1.0, std::ceil(width * reach_ / (2 * o.max_padding)))));
  const double piece = width / m;
  if (reach_ * 0.5 * piece >= reach_) return {capsule(w0, w1)};
  std::vector<PaddedHull> out;
  out.reserve(static_cast<size_t>(m));
  for (int j = 0; j < m; ++j) {
    const double b0 = j == 0 ? lo : lo + j * piece, b1 = j == m - 1 ? hi : lo + (j + 1) * piece;
    const double mid = 0.5 * (b0 + b1);
    // The subtractions below are exact to 4 ulp of |b|: added to h.
    const double h = std::max(mid - b0, b1 - mid) + 4 * kEps * std::max(std::abs(b0), std::abs(b1));
    const double c = std::cos(mid), s = std::sin(mid);
    std::vector<Point2> turned;
    turned.reserve(hull_.size());
    for (const Point2& q : hull_) turned.push_back({c * q.x - s * q.y, s * q.x + c * q.y});
    std::vector<Point2> sum = turned.size() >= 3 ? sum_with_segment(turned, w0, w1) : std::vector<Point2>{};
    if (!sum.empty()) {
      out.push_back(PaddedHull{std::move(sum), reach_ * h + e});
    } else {  // a degenerate outline (a point or a segment) or motion: the general hull
      std::vector<Point2> pts;
      for (const Point2* w : {&w0, &w1})
        for (const Point2& q : turned) pts.push_back({w->x + q.x, w->y + q.y});
      out.push_back(PaddedHull{convex_hull(std::move(pts)), reach_ * h + e});
    }
  }
  return out;
}

bool hull_clear_of(const PaddedHull& h, const Polygon2& q, double margin) {
  const double t = h.radius + margin;
  // Bounding boxes first: most pieces are far from most obstacles.
  double hx0 = h.points[0].x, hx1 = hx0, hy0 = h.points[0].y, hy1 = hy0;
  for (const Point2& p : h.points) {
    hx0 = std::min(hx0, p.x), hx1 = std::max(hx1, p.x), hy0 = std::min(hy0, p.y), hy1 = std::max(hy1, p.y);
  }
  double qx0 = q[0].x, qx1 = qx0, qy0 = q[0].y, qy1 = qy0;
  for (const Point2& p : q) {
    qx0 = std::min(qx0, p.x), qx1 = std::max(qx1, p.x), qy0 = std::min(qy0, p.y), qy1 = std::max(qy1, p.y);
  }
  // The gap between the boxes is a lower bound on the distance (per axis).
  if (qx0 - hx1 > t || hx0 - qx1 > t || qy0 - hy1 > t || hy0 - qy1 > t) return true;
  const size_t n = h.points.size();
  for (size_t i = 0; i < (n == 1 ? 1 : n); ++i) {
    const Point2& a = h.points[i];
    const Point2& b = h.points[n == 1 ? 0 : (i + 1) % n];
    for (size_t k = 0, l = q.size() - 1; k < q.size(); l = k++)
      if (segment_distance(a, b, q[l], q[k]) <= t) return false;
    if (n == 2) break;  // a capsule has one edge
  }
  for (const Point2& p : h.points)
    if (inside_polygon(p, q)) return false;
  for (const Point2& p : q)
    if (inside_convex(p, h.points)) return false;
  return true;
}

std::string Clearance::message() const {
  if (clear) return "clear";
  return "segment " + std::to_string(segment) + ": the " + what + " may touch obstacle " + std::to_string(obstacle);
}

namespace {

// The first obstacle the segment's finger capsule (w0 -> w1) or object may
// touch, or -1; *what says which. The object is tested first against the
// capsule that holds it at every orientation (conv(w0, w1) (+) B(reach + e));
// only obstacles that capsule may touch are tested against the cover's pieces,
// which are built then, once (or taken from *cover when given).
int first_touched_by(const Scene& scene, const ObjectFootprint& fp, const Point2& w0, const Point2& w1, double lo,
                     double hi, const FootprintOptions& o, const std::vector<PaddedHull>* given, std::string* what) {
  const PaddedHull finger{std::vector<Point2>{w0, w1}, scene.finger_radius};
  const PaddedHull whole = fp.capsule(w0, w1);
  std::vector<PaddedHull> built;
  const std::vector<PaddedHull>* cover = given;
  for (size_t k = 0; k < scene.obstacles.size(); ++k) {
    const Polygon2& q = scene.obstacles[k];
    const double margin = Scene::clearance_margin(
        std::max({largest_coordinate(q), std::abs(w0.x), std::abs(w0.y), std::abs(w1.x), std::abs(w1.y)}) + fp.reach());
    if (!hull_clear_of(finger, q, margin)) {
      if (what) *what = "finger";
      return static_cast<int>(k);
    }
    if (hull_clear_of(whole, q, margin)) continue;
    if (!cover) {
      built = fp.cover(w0, w1, lo, hi, o);
      cover = &built;
    }
    for (const PaddedHull& c : *cover)
      if (!hull_clear_of(c, q, margin)) {
        if (what) *what = "object";
        return static_cast<int>(k);
      }
  }
  return -1;
}

}  // namespace

int first_obstacle_touched(const Scene& scene, const ObjectFootprint& fp, const Point2& w0, const Point2& w1, double lo,
                           double hi, const FootprintOptions& o, std::string* what) {
  if (const auto broken = o.validate(); !broken.empty()) throw std::invalid_argument(options::joined(broken));
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi && std::isfinite(w0.x) && std::isfinite(w0.y) &&
        std::isfinite(w1.x) && std::isfinite(w1.y)))
    throw std::invalid_argument("first_obstacle_touched: needs finite points and lo <= hi");
  if (scene.obstacles.empty()) return -1;
  return first_touched_by(scene, fp, w0, w1, lo, hi, o, nullptr, what);
}

Clearance check_clearance(const Scene& scene, const ObjectFootprint& fp, const BoundsAlongPath& b,
                          const FootprintOptions& o, std::vector<std::vector<PaddedHull>>* covers) {
  Clearance c;
  if (covers) covers->clear();
  for (size_t i = 0; i + 1 < b.nodes.size(); ++i) {
    const auto& n0 = b.nodes[i];
    const auto& n1 = b.nodes[i + 1];
    const bool test = c.clear && !scene.obstacles.empty();
    if (!covers && !test) break;
    const Point2 w0{n0.x, n0.y}, w1{n1.x, n1.y};
    const double lo = std::min(n0.bounds.lower, n1.bounds.lower), hi = std::max(n0.bounds.upper, n1.bounds.upper);
    // The cover is built for the caller; without one, only where needed.
    std::vector<PaddedHull> cover;
    if (covers) cover = fp.cover(w0, w1, lo, hi, o);
    if (test) {
      std::string what;
      const int k = first_touched_by(scene, fp, w0, w1, lo, hi, o, covers ? &cover : nullptr, &what);
      if (k >= 0) {
        c.clear = false;
        c.segment = static_cast<int>(i);
        c.obstacle = k;
        c.what = what;
      }
    }
    if (covers) covers->push_back(std::move(cover));
  }
  return c;
}

}  // namespace pullbounds
