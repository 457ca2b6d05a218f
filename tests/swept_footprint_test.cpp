// The swept footprint and the clearance tests (pullbounds/swept_footprint.h,
// pullbounds/scene.h), against an independent long-double oracle: the exact
// outline placed at densely sampled poses (contact on the chord, theta in
// [lo, hi]) and tested point by point and polygon against polygon.
#include "geometry/random.h"
#include "pullbounds/angles.h"
#include "pullbounds/propagation.h"
#include "pullbounds/swept_footprint.h"
#include "pullbounds/table.h"
#include "simulate/table_contact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using namespace pullbounds;
using LD = long double;

struct P {
  LD x, y;
};

// The outline placed by the definition (file comment of swept_footprint.h):
// body point v at w + R(theta - a)(v - c), a = angle(cop - c).
std::vector<std::vector<P>> place(const std::vector<Polygon2>& outline, const Point2& c, const Point2& cop, LD wx,
                                  LD wy, LD theta) {
  const LD a = std::atan2(static_cast<LD>(cop.y) - c.y, static_cast<LD>(cop.x) - c.x);
  const LD cs = std::cos(theta - a), sn = std::sin(theta - a);
  std::vector<std::vector<P>> out;
  for (const auto& poly : outline) {
    std::vector<P> q;
    for (const Point2& v : poly) {
      const LD rx = static_cast<LD>(v.x) - c.x, ry = static_cast<LD>(v.y) - c.y;
      q.push_back({wx + cs * rx - sn * ry, wy + sn * rx + cs * ry});
    }
    out.push_back(q);
  }
  return out;
}

LD cross(const P& o, const P& a, const P& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

LD point_segment(const P& p, const P& a, const P& b) {
  const LD dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  LD t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
  t = std::clamp<LD>(t, 0, 1);
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

// Distance from p to conv(h) (h convex, CCW; 1 or 2 points allowed).
LD distance_to_hull(const P& p, const std::vector<Point2>& h) {
  std::vector<P> q;
  for (const Point2& v : h) q.push_back({v.x, v.y});
  if (q.size() == 1) return std::hypot(p.x - q[0].x, p.y - q[0].y);
  if (q.size() == 2) return point_segment(p, q[0], q[1]);
  bool inside = true;
  LD d = 1e300L;
  for (size_t i = 0; i < q.size(); ++i) {
    const P& a = q[i];
    const P& b = q[(i + 1) % q.size()];
    if (cross(a, b, p) < 0) inside = false;
    d = std::min(d, point_segment(p, a, b));
  }
  return inside ? 0 : d;
}

bool covered(const P& p, const std::vector<PaddedHull>& cover) {
  for (const PaddedHull& h : cover)
    if (distance_to_hull(p, h.points) <= h.radius) return true;
  return false;
}

bool segments_cross(const P& a, const P& b, const P& c, const P& d) {
  const LD d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 >= 0 && d2 <= 0) || (d1 <= 0 && d2 >= 0)) && ((d3 >= 0 && d4 <= 0) || (d3 <= 0 && d4 >= 0));
}

bool inside(const P& p, const std::vector<P>& q) {
  bool in = false;
  for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
    if ((q[i].y > p.y) != (q[j].y > p.y) && p.x < q[j].x + (p.y - q[j].y) * (q[i].x - q[j].x) / (q[i].y - q[j].y))
      in = !in;
  return in;
}

// Distance between two closed polygons (0 when they meet).
LD polygon_distance(const std::vector<P>& a, const std::vector<P>& b) {
  LD d = 1e300L;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t k = 0; k < b.size(); ++k) {
      const P &p0 = a[i], &p1 = a[(i + 1) % a.size()], &q0 = b[k], &q1 = b[(k + 1) % b.size()];
      if (segments_cross(p0, p1, q0, q1)) return 0;
      d = std::min({d, point_segment(p0, q0, q1), point_segment(p1, q0, q1), point_segment(q0, p0, p1),
                    point_segment(q1, p0, p1)});
    }
  if (inside(a[0], b) || inside(b[0], a)) return 0;
  return d;
}

// A random star-shaped polygon around (cx, cy) of mean radius r.
Polygon2 star(geometry::Random& rng, double cx, double cy, double r, int n) {
  Polygon2 q;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + rng.uniform(0.0, 0.8)) / n, rr = r * rng.uniform(0.3, 1.0);
    q.push_back({cx + rr * std::cos(a), cy + rr * std::sin(a)});
  }
  return q;
}

struct Case {
  std::vector<Polygon2> outline;
  Point2 contact, cop;
  Point2 w0, w1;
  double lo = 0, hi = 0;
};

Case random_case(geometry::Random& rng, double scale, double offset) {
  Case c;
  const int polys = rng.uniform(0.0, 1.0) < 0.2 ? 2 : 1;
  for (int i = 0; i < polys; ++i)
    c.outline.push_back(star(rng, scale * rng.uniform(-0.3, 0.3), scale * rng.uniform(-0.3, 0.3), scale,
                             3 + static_cast<int>(rng.uniform(0.0, 12.0))));
  const Point2& v = c.outline[0][0];
  c.contact = v;  // on the outline, as a finger would hold it
  c.cop = {scale * rng.uniform(-0.2, 0.2), scale * rng.uniform(-0.2, 0.2)};
  c.w0 = {offset + scale * rng.uniform(-1, 1), offset + scale * rng.uniform(-1, 1)};
  const double len = rng.uniform(0.0, 1.0) < 0.1 ? 0.0 : scale * rng.uniform(0.0, 0.2);
  const double head = rng.uniform(-kPi, kPi);
  c.w1 = {c.w0.x + len * std::cos(head), c.w0.y + len * std::sin(head)};
  c.lo = rng.uniform(-50.0, 50.0);
  const double kind = rng.uniform(0.0, 1.0);
  const double width = kind < 0.1 ? 0.0 : kind < 0.7 ? rng.uniform(0.0, 0.3) : kind < 0.95 ? rng.uniform(0.0, 7.0) : 2 * kPi;
  c.hi = c.lo + width;
  return c;
}

// Every sampled point of the outline (vertices and points along the edges),
// at every sampled pose of the segment, lies in the cover.
TEST(SweptFootprint, CoversTheOutlineAtEverySampledPose) {
  geometry::Random rng(41);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double scale = trial % 3 == 0 ? 1e-3 : trial % 3 == 1 ? 0.1 : 50.0;
    const double offset = trial % 4 == 0 ? 1e3 : 0.0;
    Case c = random_case(rng, scale, offset);
    if (trial % 13 == 0) c.w0 = {0, 0}, c.w1 = {0, 5e-324};  // a denormal motion (see the next test)
    FootprintOptions o;
    o.max_padding = std::max(1e-6, scale * rng.uniform(0.001, 0.05));
    o.max_pieces = trial % 5 == 0 ? 3 : 256;
    const ObjectFootprint fp(c.outline, c.contact, c.cop);
    const auto cover = fp.cover(c.w0, c.w1, c.lo, c.hi, o);
    ASSERT_FALSE(cover.empty());
    ASSERT_LE(cover.size(), static_cast<size_t>(o.max_pieces));
    for (int i = 0; i <= 40; ++i) {
      // Ends exactly, and a random interior.
      const LD t = i == 0 ? 0 : i == 40 ? 1 : static_cast<LD>(rng.uniform(0.0, 1.0));
      const LD th = i == 1 ? c.lo : i == 2 ? c.hi : static_cast<LD>(c.lo) + static_cast<LD>(rng.uniform(0.0, 1.0)) * (c.hi - c.lo);
      const LD wx = c.w0.x + t * (static_cast<LD>(c.w1.x) - c.w0.x), wy = c.w0.y + t * (static_cast<LD>(c.w1.y) - c.w0.y);
      for (const auto& poly : place(c.outline, c.contact, c.cop, wx, wy, th))
        for (size_t k = 0; k < poly.size(); ++k) {
          const P& a = poly[k];
          const P& b = poly[(k + 1) % poly.size()];
          for (LD f : {0.0L, 0.5L, static_cast<LD>(rng.uniform(0.0, 1.0))}) {
            const P p{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
            ASSERT_TRUE(covered(p, cover)) << "trial " << trial << " t " << static_cast<double>(t) << " theta "
                                           << static_cast<double>(th) << " vertex " << k;
            ++checked;
          }
        }
    }
    // The padding is what was asked for where the pieces allow.
    const double need = (c.hi - c.lo) * fp.reach() / (2 * o.max_padding);
    if (c.hi - c.lo < 2 * kPi && need <= o.max_pieces) {
      for (const PaddedHull& h : cover) EXPECT_LE(h.radius, o.max_padding * (1 + 1e-9) + 1e-12 * (scale + offset));
    }
  }
  EXPECT_GT(checked, 100000);
}

// Each piece is exactly conv((w0 + R(m) H) u (w1 + R(m) H)) up to rounding:
// a convex CCW polygon whose every vertex is one of those 2n points, and
// which holds all of them (the long-double hull of the candidates, recomputed
// here by gift wrapping, has every vertex on or inside the piece). Covering
// (the test above) with no larger hull than this is the cover's tightness.
TEST(SweptFootprint, EachPieceIsTheHullOfTheTwoPlacedHulls) {
  geometry::Random rng(29);
  int pieces = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double scale = trial % 3 == 0 ? 1e-3 : trial % 3 == 1 ? 0.1 : 50.0;
    Case c = random_case(rng, scale, trial % 4 == 0 ? 1e3 : 0.0);
    if (c.hi - c.lo > 1.0) c.hi = c.lo + 1.0;  // pieces, not the capsule
    if (trial % 7 == 0) c.w1 = {c.w0.x + (c.w1.x - c.w0.x) * 1e-9, c.w0.y};  // almost no motion, steep direction
    if (trial % 11 == 0) c.w0 = {0, 0}, c.w1 = {5e-324, 0};  // the least denormal motion: every cross product underflows
    FootprintOptions o;
    o.max_padding = std::max(1e-6, scale * 0.01);
    const ObjectFootprint fp(c.outline, c.contact, c.cop);
    const auto cover = fp.cover(c.w0, c.w1, c.lo, c.hi, o);
    const int m = static_cast<int>(cover.size());
    const LD tol = 1e-12L * (scale + std::abs(c.w0.x) + std::abs(c.w0.y));
    for (int j = 0; j < m; ++j) {
      const PaddedHull& h = cover[static_cast<size_t>(j)];
      // Widths up to 1 rad never need the capsule (a piece of at least 2 rad).
      ASSERT_GE(h.points.size(), 3u) << "trial " << trial << " piece " << j;
      ++pieces;
      const LD mid = c.lo + (static_cast<LD>(c.hi) - c.lo) * (j + 0.5L) / m;
      std::vector<P> cand;
      for (const Point2* w : {&c.w0, &c.w1})
        for (const Point2& q : fp.hull())
          cand.push_back({w->x + std::cos(mid) * q.x - std::sin(mid) * q.y, w->y + std::sin(mid) * q.x + std::cos(mid) * q.y});
      std::vector<P> piece;
      for (const Point2& v : h.points) piece.push_back({v.x, v.y});
      // Convex, CCW (collinear allowed).
      for (size_t i = 0; i < piece.size(); ++i)
        ASSERT_GE(cross(piece[i], piece[(i + 1) % piece.size()], piece[(i + 2) % piece.size()]), -tol * scale)
            << "trial " << trial << " piece " << j << " vertex " << i;
      // Every vertex is a candidate.
      for (const P& v : piece) {
        LD best = 1e300L;
        for (const P& q : cand) best = std::min(best, std::hypot(v.x - q.x, v.y - q.y));
        ASSERT_LE(best, tol) << "trial " << trial << " piece " << j;
      }
      // Every candidate is inside (distance to the piece within rounding).
      for (const P& q : cand) ASSERT_LE(distance_to_hull(q, h.points), tol) << "trial " << trial << " piece " << j;
    }
  }
  EXPECT_GT(pieces, 500);
}

// "Clear" is a proof: no sampled pose of the object (nor the finger) meets
// the obstacle. And it is not vacuous: obstacles a little beyond the padding
// from every sampled pose are found clear.
TEST(SweptFootprint, ClearMeansNoSampledPoseTouchesAndFarObstaclesAreClear) {
  geometry::Random rng(7);
  int clear = 0, touched = 0, far_clear = 0, far_total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double scale = trial % 2 ? 0.1 : 2.0;
    const Case c = random_case(rng, scale, 0.0);
    const ObjectFootprint fp(c.outline, c.contact, c.cop);
    Scene scene;
    scene.finger_radius = rng.uniform(0.0, 0.05) * scale;
    scene.obstacles.push_back(star(rng, c.w0.x + scale * rng.uniform(-2.5, 2.5), c.w0.y + scale * rng.uniform(-2.5, 2.5),
                                   scale * rng.uniform(0.05, 0.6), 3 + static_cast<int>(rng.uniform(0.0, 6.0))));
    ASSERT_TRUE(scene.validate().empty());
    FootprintOptions o;
    o.max_padding = 0.01 * scale;
    const int hit = first_obstacle_touched(scene, fp, c.w0, c.w1, c.lo, c.hi, o);
    std::vector<P> obstacle;
    for (const Point2& v : scene.obstacles[0]) obstacle.push_back({v.x, v.y});
    LD nearest = 1e300L;
    for (int i = 0; i <= 60; ++i) {
      const LD t = i <= 1 ? i : static_cast<LD>(rng.uniform(0.0, 1.0));
      const LD th = i == 2 ? c.lo : i == 3 ? c.hi : static_cast<LD>(c.lo) + static_cast<LD>(rng.uniform(0.0, 1.0)) * (c.hi - c.lo);
      const LD wx = c.w0.x + t * (static_cast<LD>(c.w1.x) - c.w0.x), wy = c.w0.y + t * (static_cast<LD>(c.w1.y) - c.w0.y);
      for (const auto& poly : place(c.outline, c.contact, c.cop, wx, wy, th))
        nearest = std::min(nearest, polygon_distance(poly, obstacle));
      // The finger disc.
      LD fd = inside({wx, wy}, obstacle) ? 0 : 1e300L;
      for (size_t k = 0; k < obstacle.size(); ++k)
        fd = std::min(fd, point_segment({wx, wy}, obstacle[k], obstacle[(k + 1) % obstacle.size()]));
      if (hit < 0) {
        ASSERT_GT(fd, scene.finger_radius) << "trial " << trial;
      }
    }
    if (hit < 0) {
      ++clear;
      ASSERT_GT(nearest, 0) << "trial " << trial << ": clear, but a sampled pose meets the obstacle";
    } else {
      ++touched;
    }
    // Beyond the capsule that holds every pose (chord grown by the reach),
    // the padding and the finger: must be clear.
    LD chord = 1e300L;
    const P a{c.w0.x, c.w0.y}, b{c.w1.x, c.w1.y};
    for (size_t k = 0; k < obstacle.size(); ++k)
      chord = std::min({chord, point_segment(obstacle[k], a, b), point_segment(a, obstacle[k], obstacle[(k + 1) % obstacle.size()]),
                        point_segment(b, obstacle[k], obstacle[(k + 1) % obstacle.size()])});
    if (!inside(a, obstacle) && chord > fp.reach() + o.max_padding + scene.finger_radius + 1e-9) {
      ++far_total;
      if (hit < 0) ++far_clear;
    }
  }
  EXPECT_GT(clear, 40);
  EXPECT_GT(touched, 40);
  EXPECT_GT(far_total, 10);
  EXPECT_EQ(far_clear, far_total);
}

// Tight where nothing moves: one pose (lo = hi, w0 = w1) covers the outline
// grown by rounding only, so an obstacle a little beyond the outline's extent
// in any direction (3 x max_padding away) is clear, and one reaching a
// little inside it is not.
TEST(SweptFootprint, OnePoseIsTightInEveryDirection) {
  geometry::Random rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const double scale = trial % 2 ? 0.05 : 5.0;
    Case c = random_case(rng, scale, 0.0);
    c.w1 = c.w0;
    c.hi = c.lo;
    const ObjectFootprint fp(c.outline, c.contact, c.cop);
    FootprintOptions o;
    o.max_padding = 1e-4 * scale;
    const double u = rng.uniform(-kPi, kPi), ux = std::cos(u), uy = std::sin(u);
    LD extent = -1e300L;
    for (const auto& poly : place(c.outline, c.contact, c.cop, c.w0.x, c.w0.y, c.lo))
      for (const P& v : poly) extent = std::max(extent, v.x * ux + v.y * uy);
    for (double gap : {3 * o.max_padding, -3 * o.max_padding}) {
      // A triangle whose nearest edge is the line u . x = extent + gap, extending away.
      const double e = static_cast<double>(extent) + gap, w = 10 * scale;
      Scene scene;
      scene.obstacles = {{{e * ux - w * uy, e * uy + w * ux}, {e * ux + w * uy, e * uy - w * ux},
                          {(e + w) * ux, (e + w) * uy}}};
      const int hit = first_obstacle_touched(scene, fp, c.w0, c.w1, c.lo, c.hi, o);
      if (gap > 0) EXPECT_EQ(hit, -1) << "trial " << trial << ": an obstacle 3 x padding beyond the object";
      else EXPECT_EQ(hit, 0) << "trial " << trial << ": an obstacle overlapping the object";
    }
  }
}

// The lemma behind one interval per segment: on a segment (constant phi) the
// propagated bounds, and the true orientation of adversarial and random
// distributions, stay within [min(l0, l1), max(u0, u1)] of its ends.
TEST(SweptFootprint, OneSegmentStaysBetweenItsEndBounds) {
  const Table t = Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  const ObjectEntry& obj = t.objects().front();
  geometry::Random rng(3);
  for (size_t k = 0; k < obj.contacts.size(); ++k) {
    const BoundPropagator prop(t.curves(obj.name, k, "fraction_0.25"));
    const simulate::TableContact sim(obj, k, "fraction_0.25");
    for (int trial = 0; trial < 30; ++trial) {
      const double rho0 = trial < 3 ? trial * kPi / 2 : rng.uniform(-kPi, kPi), w0 = rng.uniform(0.0, 0.3);
      const double d = rng.uniform(0.01, 0.3), phi = rng.uniform(-kPi, kPi);
      const double th0 = phi - kPi + rho0;
      const OrientationInterval b0{th0 - w0, th0 + w0};
      const auto whole = prop.propagate({0, 0}, b0, {{d, phi}});
      const double lo = std::min(b0.lower, whole.final_bounds().lower), hi = std::max(b0.upper, whole.final_bounds().upper);
      std::vector<Segment> fine(50, Segment{d / 50, phi});
      const auto steps = prop.propagate({0, 0}, b0, fine);
      for (const auto& n : steps.nodes) {
        // Sub-step propagation lifts each of its 50 flows by its own rounding
        // guard (linear_bound.h: 1e-12 (1 + |coefficients|) per piece): allow it.
        EXPECT_GE(n.bounds.lower, lo - 1e-7) << "excess " << lo - n.bounds.lower << " trial " << trial;
        EXPECT_LE(n.bounds.upper, hi + 1e-7) << "excess " << n.bounds.upper - hi << " trial " << trial;
      }
      // The true motion on six trials per contact (it is slow). Trial 15 took
      // minutes on contact 1 (extreme:15) while the simulator's root finder
      // returned a bracket midpoint at some rho: a jump in omega that the
      // integrator chased with 1e5 steps (TrueMotion.OmegaIsTheRootOnARealSupportAtRandomRho).
      if (trial % 6 && trial != 15) continue;
      for (const std::string& spec : {"random:" + std::to_string(trial), "extreme:" + std::to_string(trial), std::string("uniform")}) {
        const simulate::TrueMotion motion = sim.motion(simulate::DistributionSpec::parse(spec));
        for (double start : {b0.lower, b0.upper, th0}) {
          for (const auto& n : motion.simulate({0, 0}, start, fine, 1e-11)) {
            EXPECT_GE(n.theta, lo - 1e-9) << spec;
            EXPECT_LE(n.theta, hi + 1e-9) << spec;
          }
        }
      }
    }
  }
}

TEST(Scene, ValidateNamesEachBrokenRule) {
  Scene s;
  s.obstacles = {{{0, 0}, {1, 1}, {1, 0}, {0, 1}},            // bow tie
                 {{0, 0}, {1, 0}},                            // too few
                 {{0, 0}, {1, 0}, {2, 0}},                    // zero area
                 {{0, 0}, {1, 0}, {NAN, 1}},                  // not finite
                 {{0, 0}, {1, 0}, {1, 0}, {0, 1}}};           // repeated vertex
  s.finger_radius = -1;
  const auto broken = s.validate();
  ASSERT_EQ(broken.size(), 6u);
  EXPECT_NE(broken[0].find("Scene::obstacles[0] = 4 vertices: is not simple"), std::string::npos) << broken[0];
  EXPECT_NE(broken[1].find("at least 3"), std::string::npos) << broken[1];
  EXPECT_NE(broken[2].find("zero area"), std::string::npos) << broken[2];
  EXPECT_NE(broken[3].find("finite"), std::string::npos) << broken[3];
  EXPECT_NE(broken[4].find("repeats"), std::string::npos) << broken[4];
  EXPECT_NE(broken[5].find("Scene::finger_radius"), std::string::npos) << broken[5];
  Scene ok;
  ok.obstacles = {{{0, 0}, {0, 1}, {1, 1}, {1, 0}}};  // clockwise is fine
  EXPECT_TRUE(ok.validate().empty());
}

}  // namespace
