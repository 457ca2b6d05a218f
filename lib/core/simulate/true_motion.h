#pragma once
// The true quasi-static motion of an object under ONE known pressure
// distribution p (docs/theory.md §3-§5): at deviation rho the angular velocity is the
// root of the total friction moment about the contact,
//
//   M_p(omega) = sum_i p_i g(x_i; omega) = 0     (x_i in the contact frame),
//
// which is unique because M_p is non-increasing in omega (docs/theory.md §4), and lies
// in the perpendicular-bisector bracket between 0 and -2 c_x / |c|^2. It is
// found by safeguarded Newton (dM/domega = sum p_i dg_i) to 1e-13 rad/m.
// A support point sitting exactly on the rotation centre contributes a
// set-valued moment; the sign change of M_p is found all the same.
//
// Along a path the orientation theta (docs/theory.md §2: world angle of contact -> CoP)
// obeys theta' = omega(theta - phi + pi), integrated per segment with the
// Dormand-Prince 5(4) integrator of the runtime (local error `tolerance`).
// Thread-safe after construction (const).

#include "geometry/polygon.h"
#include "pullbounds/path.h"
#include "simulate/pressure_distribution.h"

#include <vector>

namespace pullbounds::simulate {

class TrueMotion {
 public:
  // support: body frame; p: one weight per support point; contact != cop.
  TrueMotion(const std::vector<Vec2>& support, const PressureDistribution& p, const Vec2& contact, const Vec2& cop);

  // omega at deviation rho, rad per metre of contact travel.
  double omega(double rho) const;

  struct Node {
    double s = 0;          // distance pulled, m
    double x = 0, y = 0;   // contact, world, m
    double theta = 0;      // rad, unwrapped
  };
  // nodes[0] = start, nodes[i] = after segment i - 1.
  std::vector<Node> simulate(const ContactPoint& start, double theta0, const std::vector<Segment>& path,
                             double tolerance = 1e-10) const;

 private:
  std::vector<Vec2> points_;    // p_i > 0 only, relative to the contact, body axes
  std::vector<double> weights_;
  Vec2 cop_rel_;                // CoP relative to the contact, body axes
  double cop_distance_ = 0;
  double cop_angle_ = 0;        // body angle of the contact -> CoP vector
  // No mutable state: concurrent calls on one instance are safe.
};

}  // namespace pullbounds::simulate
