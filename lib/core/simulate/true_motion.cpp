#include "simulate/true_motion.h"

#include "mechanics/moment.h"
#include "pullbounds/angles.h"
#include "pullbounds_internal/dormand_prince.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds::simulate {

TrueMotion::TrueMotion(const std::vector<Vec2>& support, const PressureDistribution& p, const Vec2& contact,
                       const Vec2& cop) {
  if (p.p.size() != support.size()) throw std::invalid_argument("distribution and support sizes differ");
  cop_rel_ = cop - contact;
  cop_distance_ = cop_rel_.norm();
  if (!(cop_distance_ > 0.0)) throw std::invalid_argument("the CoP coincides with the contact");
  cop_angle_ = std::atan2(cop_rel_.y(), cop_rel_.x());
  for (size_t i = 0; i < support.size(); ++i)
    if (p.p[i] > 0.0) {
      points_.push_back(support[i] - contact);
      weights_.push_back(p.p[i]);
    }
}

double TrueMotion::omega(double rho) const {
  const double sr = std::sin(rho);
  if (std::abs(sr) <= kPullLineSine) return 0.0;  // CoP on the pull line (docs/theory.md §4: {0})
  // Frame rotation: the CoP (body angle cop_angle_) goes to angle -pi/2 + rho.
  const double turn = -0.5 * kPi + rho - cop_angle_;
  const double ct = std::cos(turn), st = std::sin(turn);
  const double cx = cop_distance_ * sr;
  auto total = [&](double w, double& dm) {
    double m = 0.0;
    dm = 0.0;
    for (size_t i = 0; i < points_.size(); ++i) {
      const Vec2& q = points_[i];
      const auto g = mechanics::moment(ct * q.x() - st * q.y(), st * q.x() + ct * q.y(), w);
      m += weights_[i] * g.g;
      dm += weights_[i] * g.dg;
    }
    return m;
  };
  const double edge = -2.0 * cx / (cop_distance_ * cop_distance_);
  double lo = std::min(edge, 0.0), hi = std::max(edge, 0.0);
  // Widen by a hair so that the bisector bound itself is inside.
  const double pad = 1e-12 * (1.0 + std::abs(edge));
  lo -= pad;
  hi += pad;
  // Safeguarded Newton. A Newton step is taken only if it stays inside the
  // bracket and is at most half the step before the previous one; otherwise
  // the bracket is bisected. So the steps shrink geometrically whichever is
  // taken, and the search ends when a step is below 1e-13 rad/m (Newton
  // converged at w) or the bracket is (its midpoint). Returning the midpoint
  // after a run of one-sided Newton steps would be wrong: the far end of the
  // bracket never moves then (M is convex or concave on that side).
  double w = 0.5 * (lo + hi);
  double step = hi - lo, older = step;
  for (int it = 0; it < 400 && hi - lo > 1e-13; ++it) {
    double dm = 0.0;
    const double m = total(w, dm);
    if (m == 0.0) return w;
    if (m > 0.0) lo = w;  // M non-increasing: the root is to the right
    else hi = w;
    const double newton = dm < 0.0 ? w - m / dm : std::numeric_limits<double>::quiet_NaN();
    const bool take = newton > lo && newton < hi && 2.0 * std::abs(newton - w) <= std::abs(older);
    older = step;
    const double next = take ? newton : 0.5 * (lo + hi);
    step = next - w;
    w = next;
    if (take && std::abs(step) <= 1e-13) return w;
  }
  return 0.5 * (lo + hi);
}

std::vector<TrueMotion::Node> TrueMotion::simulate(const ContactPoint& start, double theta0,
                                                   const std::vector<Segment>& path, double tolerance) const {
  std::vector<Node> out;
  out.reserve(path.size() + 1);
  Node n;
  n.x = start.x;
  n.y = start.y;
  n.theta = theta0;
  out.push_back(n);
  double hint = 0.002;
  for (const Segment& seg : path) {
    const double shift = kPi - seg.heading;
    n.theta = integrate_autonomous([&](double th) { return omega(th + shift); }, n.theta, seg.length, tolerance,
                                   hint, 1000000);
    n.s += seg.length;
    n.x += seg.length * std::cos(seg.heading);
    n.y += seg.length * std::sin(seg.heading);
    out.push_back(n);
  }
  return out;
}

}  // namespace pullbounds::simulate
