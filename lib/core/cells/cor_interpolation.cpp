#include "cells/cor_interpolation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pullbounds::solve::cells_detail {

// Declared and documented in cells/cor_interpolation.h.
double cor_interpolation_penalty(const mechanics::ContactFrame& frame_a, const mechanics::ContactFrame& frame_b,
                                 const Eigen::Vector2d& pa, const Eigen::Vector2d& pb, double r_max, double w,
                                 double axis_sign) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  // x_frame = Rot(phi) (x_body - contact), so b's coordinates are Q a's with
  // Q = Rot(phi_b - phi_a), and a vector v of b's frame reads Q^T v in a's.
  const double cq = frame_b.cos_angle * frame_a.cos_angle + frame_b.sin_angle * frame_a.sin_angle;
  const double sq = frame_b.sin_angle * frame_a.cos_angle - frame_b.cos_angle * frame_a.sin_angle;
  auto to_a = [&](const Eigen::Vector2d& v) { return Eigen::Vector2d(cq * v.x() + sq * v.y(), -sq * v.x() + cq * v.y()); };
  const Eigen::Vector2d ua(axis_sign, 0.0);
  const Eigen::Vector2d ub = to_a(ua);  // b's axis, in a's frame
  const Eigen::Vector2d pb_a = to_a(pb);
  const double spread = std::max(0.0, (pa - pb_a).dot(ub - ua)) / 4.0;
  const double big = std::max(pa.norm(), pb.norm());
  const double sagitta = big * w * w / 8.0;
  const double penalty = r_max * (spread + sagitta);
  return penalty * (1.0 + 64.0 * eps) + 16.0 * eps * big * r_max;
}

}  // namespace pullbounds::solve::cells_detail
