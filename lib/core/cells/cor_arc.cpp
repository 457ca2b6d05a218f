#include "cells/cor_arc.h"

#include "solve/frame_problem.h"

#include <algorithm>

namespace pullbounds::solve::cells_detail {

// Each function is documented where it is declared (cells/cor_arc.h).
FramePolygons region_in_frame(const geometry::Region& region, const mechanics::ContactFrame& frame) {
  FramePolygons out;
  for (const auto& poly : region) {
    std::vector<Vec2> v;
    for (const Vec2& p : poly.vertices) v.push_back(frame.to_frame(p));
    out.push_back(std::move(v));
  }
  return out;
}

bool arc_meets_region(const FramePolygons& polys, const geometry::Region& region,
                      const mechanics::ContactFrame& frame, const CorArc& arc, double R) {
  // The closed region (FrameProblem::cor_inside): an arc end on the outline meets it.
  for (double t : {arc.theta0 - arc.dplus, arc.theta0 + arc.dminus})
    if (geometry::on_or_inside(region, frame.to_body(Vec2(R * std::cos(t), R * std::sin(t))), kCorBoundaryShare * R))
      return true;
  for (const auto& v : polys) {
    for (size_t i = 0, n = v.size(); i < n; ++i) {
      const Vec2 p = v[i], q = v[(i + 1) % n];
      const Vec2 e = q - p;
      // |p + t e|^2 = R^2: a t^2 + 2 b t + c = 0.
      const double a = e.squaredNorm(), b = p.dot(e), c = p.squaredNorm() - R * R;
      if (!(a > 0)) continue;
      const double disc = b * b - a * c;
      if (disc < 0) continue;
      const double sq = std::sqrt(disc);
      for (double t : {(-b - sq) / a, (-b + sq) / a}) {
        if (t < 0 || t > 1) continue;
        const Vec2 x = p + t * e;
        if (arc.contains_angle(std::atan2(x.y(), x.x()))) return true;
      }
    }
  }
  return false;
}

std::vector<double> arc_event_radii(const FramePolygons& polys, const CorArc& arc) {
  std::vector<double> radii;
  for (const auto& v : polys) {
    for (size_t i = 0, n = v.size(); i < n; ++i) {
      const Vec2 p = v[i], q = v[(i + 1) % n];
      if (arc.contains_angle(std::atan2(p.y(), p.x()))) radii.push_back(p.norm());
      const Vec2 e = q - p;
      const double ee = e.squaredNorm();
      if (ee > 0) {
        const double t = -p.dot(e) / ee;
        if (t > 0 && t < 1) {
          const Vec2 f = p + t * e;
          if (arc.contains_angle(std::atan2(f.y(), f.x()))) radii.push_back(f.norm());
        }
      }
      for (double ang : {arc.theta0 - arc.dplus, arc.theta0 + arc.dminus}) {
        const Vec2 u(std::cos(ang), std::sin(ang));
        // p + s e = R u  =>  cross(u, p) + s cross(u, e) = 0.
        const double cue = u.x() * e.y() - u.y() * e.x();
        if (cue == 0) continue;
        const double s = -(u.x() * p.y() - u.y() * p.x()) / cue;
        if (s < 0 || s > 1) continue;
        const double R = (p + s * e).dot(u);
        if (R > 0) radii.push_back(R);
      }
    }
  }
  return radii;
}

}  // namespace pullbounds::solve::cells_detail
