#include "geometry/discretize.h"
#include "geometry/npod.h"
#include "geometry/polygon.h"
#include "geometry/polygon_validity.h"
#include "geometry/shapes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pg = pullbounds::geometry;

TEST(Polygon, RectangleAreaCentroidPerimeter) {
  const pg::Polygon r = pg::rectangle(0.3, 0.2, pg::Vec2(1.0, -2.0));
  EXPECT_NEAR(pg::signed_area(r), 0.06, 1e-15);
  EXPECT_NEAR(pg::perimeter(r), 1.0, 1e-15);
  EXPECT_NEAR((pg::area_centroid(r) - pg::Vec2(1.0, -2.0)).norm(), 0.0, 1e-14);
}

TEST(Polygon, TriangleCentroidIsVertexMean) {
  const pg::Polygon t{{{0.045, 0.045}, {-0.0809, 0.045}, {0.045, -0.08087}}};
  const pg::Vec2 mean = (t.vertices[0] + t.vertices[1] + t.vertices[2]) / 3.0;
  EXPECT_NEAR((pg::area_centroid(t) - mean).norm(), 0.0, 1e-15);
  // The MIT dataset gives tri1's centroid as about (0.00303, 0.00304).
  EXPECT_NEAR(mean.x(), 0.00303, 1e-5);
}

TEST(Polygon, EllipseAreaConvergesToPiAB) {
  const double a = 0.0525, b = 0.0785;
  const double exact = M_PI * a * b;
  const double err100 = std::abs(pg::signed_area(pg::ellipse(a, b, 100)) - exact) / exact;
  // Inscribed n-gon: area ratio sin(2pi/n) n / (2pi).
  EXPECT_NEAR(err100, 1.0 - 100 * std::sin(2 * M_PI / 100) / (2 * M_PI), 1e-12);
  EXPECT_LT(err100, 1e-3);  // the 0.1% the MIT config promises
}

TEST(Polygon, ContainsAndArcLength) {
  const pg::Polygon sq = pg::rectangle(2, 2);
  EXPECT_TRUE(pg::contains(sq, {0.5, -0.5}));
  EXPECT_FALSE(pg::contains(sq, {1.5, 0}));
  // Vertex 0 is (-1,-1); walking CCW, arc length 3 lands at (1, 0).
  EXPECT_NEAR((pg::point_at_arc_length(sq, 3.0) - pg::Vec2(1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((pg::point_at_arc_length(sq, 8.0) - pg::Vec2(-1, -1)).norm(), 0, 1e-15);
}

TEST(Polygon, SimplicityCheck) {
  EXPECT_TRUE(pg::is_simple(pg::rectangle(1, 1)));
  const pg::Polygon bowtie{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}};
  EXPECT_FALSE(pg::is_simple(bowtie));
  const pg::Polygon repeated{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}};
  EXPECT_FALSE(pg::is_simple(repeated));
}

TEST(Polygon, ConvexHullOfSquareWithInteriorPoints) {
  std::vector<pg::Vec2> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.7}};
  const auto hull = pg::convex_hull(pts);
  EXPECT_EQ(hull.size(), 4u);
  EXPECT_TRUE(pg::in_convex_polygon(hull, {0.3, 0.3}, 0));
  EXPECT_FALSE(pg::in_convex_polygon(hull, {1.1, 0.3}, 1e-9));
}

TEST(Discretize, RectangleCountsMatchClosedForm) {
  // Rectangle [-0.045, 0.045]^2 at h = 4 mm: interior grid multiples of h in
  // (-0.045, 0.045): k in [-11, 11] -> 23 per axis; outline: 4 edges of
  // 90 mm split into ceil(90/4) = 23 parts each.
  const pg::Polygon r = pg::rectangle(0.09, 0.09);
  EXPECT_EQ(pg::discretize_interior_grid({r}, 0.004).size(), 23u * 23u);
  EXPECT_EQ(pg::discretize_outline(r, 0.004).size(), 4u * 23u);
  const auto outline = pg::discretize_outline(r, 0.004);
  for (const auto& p : outline) EXPECT_LT(pg::distance_to_boundary(r, p), 1e-15);
}

TEST(Discretize, GridPointsAreMultiplesOfSpacing) {
  const pg::Polygon e = pg::ellipse(0.05, 0.03, 64, pg::Vec2(0.0013, 0.002));
  const double h = 0.005;
  for (const auto& p : pg::discretize_interior_grid({e}, h)) {
    EXPECT_NEAR(p.x() / h, std::round(p.x() / h), 1e-9);
    EXPECT_NEAR(p.y() / h, std::round(p.y() / h), 1e-9);
    EXPECT_TRUE(pg::contains(e, p));
  }
}

TEST(Npod, FeetStayInTheirSectorsWithTheRequestedArea) {
  for (int feet = 2; feet <= 4; ++feet)
    for (uint64_t seed = 0; seed < 30; ++seed) {
      pg::NpodOptions o;
      o.feet = feet;
      const pg::Npod pod = pg::generate_npod(o, seed);
      ASSERT_EQ(pod.feet.size(), static_cast<size_t>(feet));
      const double disc = M_PI * o.radius * o.radius;
      for (int i = 0; i < feet; ++i) {
        const double a = std::abs(pg::signed_area(pod.feet[i])) / disc * feet;
        // Inscribed 48-gon loses < 0.3% of the ellipse area.
        EXPECT_GE(a, (o.area_fraction - o.area_jitter) * 0.99);
        EXPECT_LE(a, o.area_fraction + o.area_jitter);
        for (const auto& v : pod.feet[i].vertices) {
          EXPECT_LE(v.norm(), o.radius + 1e-12);
          double ang = std::atan2(v.y(), v.x());
          if (ang < 2 * M_PI * i / feet - 1e-12) ang += 2 * M_PI;
          EXPECT_GE(ang, 2 * M_PI * i / feet - 1e-12);
          EXPECT_LE(ang, 2 * M_PI * (i + 1) / feet + 1e-12);
        }
      }
      // Same seed, same pod.
      const pg::Npod again = pg::generate_npod(o, seed);
      EXPECT_EQ(again.feet[0].vertices[3], pod.feet[0].vertices[3]);
    }
}
