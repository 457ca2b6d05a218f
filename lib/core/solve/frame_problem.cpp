#include "solve/frame_problem.h"

#include "mechanics/moment.h"

#include "pullbounds/angles.h"

#include <algorithm>
#include <cmath>

namespace pullbounds::solve {

FrameProblem make_frame_problem(const mechanics::SupportSet& set, double rho) {
  FrameProblem fp;
  fp.set = &set;
  fp.mass_cap = set.mass_cap;
  fp.frame = mechanics::contact_frame(set.contact, set.cop, rho);
  const size_t n = set.points.size();
  fp.x1.resize(n);
  fp.x2.resize(n);
  // ContactFrame::to_frame, spelled out over the arrays so that it
  // vectorises; L = max |q_i| as sqrt(max |q_i|^2), the same number (sqrt is
  // correctly rounded, hence monotone).
  const double c = fp.frame.cos_angle, sn = fp.frame.sin_angle;
  const double ox = fp.frame.origin.x(), oy = fp.frame.origin.y();
  const geometry::Vec2* p = set.points.data();
  double* x1 = fp.x1.data();
  double* x2 = fp.x2.data();
  double max2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double rx = p[i].x() - ox, ry = p[i].y() - oy;
    const double qx = c * rx - sn * ry, qy = sn * rx + c * ry;
    x1[i] = qx;
    x2[i] = qy;
    max2 = std::max(max2, qx * qx + qy * qy);
  }
  double scale = std::sqrt(max2);
  // The CoP in the frame is exactly d (sin rho, -cos rho); use that form, not
  // the rotated vector, so that rho = 0 gives c_x = 0 exactly.
  const double d = (set.cop - set.contact).norm();
  scale = std::max(scale, d);
  fp.scale = scale;
  for (size_t i = 0; i < n; ++i) {
    fp.x1[i] /= scale;
    fp.x2[i] /= scale;
  }
  // rho = +-pi as doubles (sin = 1.2e-16) is the unstable pose: snap c_x to 0
  // so that both solvers return {0} there instead of a 1e-16-wide problem.
  const double s = std::sin(rho);
  fp.cop_x1 = std::abs(s) <= kPullLineSine ? 0.0 : d * s / scale;
  fp.cop_x2 = -d * std::cos(rho) / scale;
  return fp;
}

double FrameProblem::bracket_end() const {
  const double c2 = cop_x1 * cop_x1 + cop_x2 * cop_x2;
  return -2.0 * cop_x1 / c2 / scale;
}

bool FrameProblem::cor_inside(double omega) const {
  if (omega == 0.0) return false;
  const geometry::Vec2 cor_body = frame.to_body(geometry::Vec2(mechanics::rotation_centre(omega), 0.0));
  // The closed region: a COR on the outline is a point of the support, and
  // a mass there has the set-valued moment (docs/theory.md §3). "On" within
  // the rounding of the COR's body coordinates (kCorBoundaryShare of the
  // object's reach): enough for a COR that travels along an edge, and small
  // enough that the point model agrees with the cells' exact arc test to the
  // root tolerance.
  return geometry::on_or_inside(set->cor_region, cor_body, kCorBoundaryShare * scale);
}

double load_cor_columns(const FrameProblem& fp, double w, double sign, double* x, double* y, double* cap,
                        double* cost, double* dcost) {
  const int n = fp.size();
  if (!fp.cor_inside(w / fp.scale)) {
    for (int k = n; k < n + 2; ++k) x[k] = y[k] = cap[k] = cost[k] = dcost[k] = 0.0;
    return 0.0;
  }
  const double xr = mechanics::rotation_centre(w);
  const double dabs = -std::copysign(1.0, w) / (w * w);  // d|x_r|/dw
  for (int k = 0; k < 2; ++k) {
    const double s = k == 0 ? -1.0 : 1.0;
    x[n + k] = xr;
    y[n + k] = 0.0;
    cap[n + k] = fp.mass_cap;
    cost[n + k] = sign * s * std::abs(xr);
    dcost[n + k] = sign * s * dabs;
  }
  return 1.0 / (w * w);
}

}  // namespace pullbounds::solve
