// Break-it test of the COR interpolation penalty (cells/cor_interpolation.h):
// over random cells, duals and frames, the loss of the interpolated duals'
// reduced cost on the COR columns,
//   R [(1 - t) p^a . (u_t - u_a) + t p^b . (u_t - u_b)],
// computed here independently (each end's dual in its own frame, the COR of
// the frame at rho_t placed in the body by ContactFrame::to_body and read
// back in a's and b's frames by to_frame, in long double at 2001 t), never
// exceeds the penalty; the penalty is not vacuous (the worst ratio comes
// close to 1), and dropping either of its terms breaks it.

#include "cells/cor_interpolation.h"
#include "mechanics/support_set.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace {

namespace pm = pullbounds::mechanics;
using pullbounds::geometry::Vec2;

struct Loss {
  double total;   // sup over t of the loss
  double spread;  // the same with the arc replaced by its chord (the spread term alone)
};

// The COR direction of the frame at rho, in `frame`'s coordinates (unit).
Eigen::Matrix<long double, 2, 1> cor_direction(const pm::ContactFrame& frame, const Vec2& contact, const Vec2& cop,
                                               double rho, double axis_sign) {
  const pm::ContactFrame at = pm::contact_frame(contact, cop, rho);
  const Vec2 body = at.to_body(Vec2(axis_sign, 0.0));  // unit distance from the contact
  const Vec2 f = frame.to_frame(body);
  Eigen::Matrix<long double, 2, 1> u(f.x(), f.y());
  return u / u.norm();
}

Loss loss(const Vec2& contact, const Vec2& cop, double rho_a, double w, const Eigen::Vector2d& pa,
          const Eigen::Vector2d& pb, double r_max, double axis_sign) {
  const pm::ContactFrame fa = pm::contact_frame(contact, cop, rho_a), fb = pm::contact_frame(contact, cop, rho_a + w);
  const auto ua = cor_direction(fa, contact, cop, rho_a, axis_sign);
  const auto ub = cor_direction(fb, contact, cop, rho_a + w, axis_sign);  // b's own axis, in b's frame
  const auto ub_in_a = cor_direction(fa, contact, cop, rho_a + w, axis_sign);
  const auto ua_in_b = cor_direction(fb, contact, cop, rho_a, axis_sign);
  const Eigen::Matrix<long double, 2, 1> pal = pa.cast<long double>(), pbl = pb.cast<long double>();
  Loss out{-1e300, -1e300};
  for (int k = 0; k <= 2000; ++k) {
    const long double t = k / 2000.0L;
    const double rho_t = rho_a + static_cast<double>(t) * w;
    const auto ut_a = cor_direction(fa, contact, cop, rho_t, axis_sign);
    const auto ut_b = cor_direction(fb, contact, cop, rho_t, axis_sign);
    const long double arc = (1 - t) * pal.dot(ut_a - ua) + t * pbl.dot(ut_b - ub);
    // The chord in each frame instead of the arc.
    const auto ct_a = (1 - t) * ua + t * ub_in_a, ct_b = (1 - t) * ua_in_b + t * ub;
    const long double chord = (1 - t) * pal.dot(ct_a - ua) + t * pbl.dot(ct_b - ub);
    out.total = std::max(out.total, static_cast<double>(r_max * arc));
    out.spread = std::max(out.spread, static_cast<double>(r_max * chord));
  }
  return out;
}

TEST(CorInterpolation, PenaltyBoundsTheLossOnTheArcAndBothTermsAreNeeded) {
  std::mt19937_64 rng(2027);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  bool sagitta_needed = false, spread_needed = false;
  int cases = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double scale = std::pow(10.0, -3.0 + 6.0 * u(rng));
    const Vec2 contact(scale * (u(rng) - 0.5), scale * (u(rng) - 0.5));
    const double phi = 2 * M_PI * u(rng);
    const Vec2 cop = contact + scale * (0.01 + u(rng)) * Vec2(std::cos(phi), std::sin(phi));
    const double rho_a = -M_PI + 2 * M_PI * u(rng);
    const double w = std::pow(10.0, -6.0 + 5.3 * u(rng));  // 1e-6 .. 0.2 rad
    const double r_max = scale * std::pow(10.0, -2.0 + 3.0 * u(rng));
    const double axis_sign = u(rng) < 0.5 ? 1.0 : -1.0;
    const double mag = std::pow(10.0, -2.0 + 3.0 * u(rng));
    Eigen::Vector2d pa(mag * (2 * u(rng) - 1), mag * (2 * u(rng) - 1));
    Eigen::Vector2d pb = pa;
    // Duals that agree (one basis across the cell), nearly agree, or differ.
    const int kind = trial % 3;
    if (kind == 1) pb += 1e-3 * mag * Eigen::Vector2d(2 * u(rng) - 1, 2 * u(rng) - 1);
    if (kind == 2) pb = Eigen::Vector2d(mag * (2 * u(rng) - 1), mag * (2 * u(rng) - 1));
    const pm::ContactFrame fa = pm::contact_frame(contact, cop, rho_a), fb = pm::contact_frame(contact, cop, rho_a + w);
    const double penalty = pullbounds::solve::cells_detail::cor_interpolation_penalty(fa, fb, pa, pb, r_max, w, axis_sign);
    const Loss l = loss(contact, cop, rho_a, w, pa, pb, r_max, axis_sign);
    ASSERT_GE(penalty, 0.0);
    // Long double sampling: allow its rounding (a few ulps of r_max |p|).
    const double slack = 1e-12 * r_max * std::max(pa.norm(), pb.norm());
    ASSERT_LE(l.total, penalty + slack) << "trial " << trial << " w " << w << " kind " << kind;
    worst = std::max(worst, l.total / std::max(penalty, 1e-300));
    const double sagitta = r_max * std::max(pa.norm(), pb.norm()) * w * w / 8.0;
    if (l.total > penalty - sagitta + slack) sagitta_needed = true;        // the spread term alone fails
    if (l.total > sagitta + slack && l.spread > slack) spread_needed = true;  // the sagitta term alone fails
    ++cases;
  }
  std::printf("COR interpolation: %d cases, worst loss / penalty %.3f\n", cases, worst);
  EXPECT_GT(worst, 0.5);
  EXPECT_TRUE(sagitta_needed);
  EXPECT_TRUE(spread_needed);
}

}  // namespace
