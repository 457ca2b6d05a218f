#pragma once
// Where a node's rotation centre can be over a cell: the COR arc (the COR of
// node j sweeps a circle arc in frame j as rho runs over the cell) and where
// it meets the region; cells/cell_solver.h has the derivation. Internal to
// lib/core/cells.

#include "cells/cell_detail.h"
#include "mechanics/support_set.h"
#include "pullbounds/angles.h"

#include <cmath>
#include <vector>

namespace pullbounds::solve::cells_detail {

// Angle difference wrapped to (-pi, pi].
inline double wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a;
}

// The COR arc of node j at radius R on side theta0 (0: x_r > 0, pi: x_r < 0):
// frame-j angles theta0 + [-dplus, dminus] (see the header).
// Closed, with the rounding of an angle allowed: where the COR travels on an
// outline edge through the contact (the frame's x-axis along the edge), the
// circle meets that edge at angle 0 up to rounding, and a cell next to that
// node must see it (the point model's region is closed too, FrameProblem).
struct CorArc {
  double theta0, dminus, dplus;
  bool contains_angle(double phi) const {
    const double t = wrap(phi - theta0);
    return t >= -dplus - kArcAngleSlack && t <= dminus + kArcAngleSlack;
  }
};

// Region polygons in frame-j coordinates (unscaled).
using FramePolygons = std::vector<std::vector<Vec2>>;

FramePolygons region_in_frame(const geometry::Region& region, const mechanics::ContactFrame& frame);

// Whether the arc of radius R meets the region (frame-j polygons; `frame` maps back to body).
bool arc_meets_region(const FramePolygons& polys, const geometry::Region& region,
                      const mechanics::ContactFrame& frame, const CorArc& arc, double R);

// Radii at which arc ∩ region can change: arc ends crossing edges, vertices
// inside the angle range, edge tangencies inside the angle range.
std::vector<double> arc_event_radii(const FramePolygons& polys, const CorArc& arc);

}  // namespace pullbounds::solve::cells_detail
