#pragma once
// Parametric outlines (metres, body frame, counter-clockwise).

#include "geometry/polygon.h"

namespace pullbounds::geometry {

// Axis-aligned rectangle of the given width (x) and height (y) centred at `centre`.
Polygon rectangle(double width, double height, const Vec2& centre = Vec2::Zero());
// Ellipse with semi-axes a (x) and b (y), rotated by `angle` radians, as a
// `vertices`-gon inscribed in it (vertex k at parameter 2 pi k / vertices).
Polygon ellipse(double a, double b, int vertices, const Vec2& centre = Vec2::Zero(),
                double angle = 0.0);
// Regular polygon with vertex k at angle start_angle + 2 pi k / sides.
Polygon regular_polygon(int sides, double circumradius, const Vec2& centre = Vec2::Zero(),
                        double start_angle = 0.0);

}  // namespace pullbounds::geometry
