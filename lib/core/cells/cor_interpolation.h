#pragma once
// Interpolating the rotation centre across a cell (docs/theory.md §9), for
// the affine levels of uncapped classes. Pure function: thread-safe.
//
// Why. Where the COR lies in the support region its two columns (moments
// +-R, R = |x_r|) sit, in the body, at a point that turns with rho: in the
// frame of the cell's low end a it is R u_t, u_t on the unit arc from u_a
// (the frame's axis) to u_b (the axis of b's frame, seen from a), at angle
// linear in t (rho_t = rho_a + t w). Enclosing the whole arc (its triangle)
// lets every end problem put the COR anywhere on the cell, which is a
// first-order relaxation: its bound sits about |d omega / d rho| w above
// the curve. Interpolating the duals instead is second order:
//
// Let each end e solve its interval relaxation over the level's omega range
// W (omega_cover.h, min form) with the COR columns at R u_e only (R at both
// ends of W), and let pi^e = (pi0^e, p^e) be the duals that weak duality
// used (lp/weak_dual_bound.h: pi0 lowered so that every uncapped reduced
// cost d^e_j >= 0), value v^e <= D^e(pi^e), everything written in a's frame
// (p^b turned from b's frame: p . x is frame-free). At rho_t take pi(t) =
// (1 - t) pi^a + t pi^b. For a real support point, its lifted cost at rho_t
// is >= (1 - t) c^a_j + t c^b_j (the lifts' interpolation, §9, and the
// costs' monotonicity over W), so its reduced cost is >= (1 - t) d^a_j + t
// d^b_j >= 0. For a COR column at R in W's range (its cost c(R) = +-R is
// the same at every rho, and linear in R with its position, so the two R's
// columns bound it):
//   d_t(R) = (1 - t) d^a(R) + t d^b(R) - R [(1 - t) p^a . (u_t - u_a) + t p^b . (u_t - u_b)].
// With u_t = u_a + t (u_b - u_a) + s_t, |s_t| <= w^2 / 8 (a unit arc's
// distance from its chord when parametrised by angle, at most w^2 / 8 times
// |u''| = 1), the bracket equals
//   t (1 - t) (p^a - p^b) . (u_b - u_a) + ((1 - t) p^a + t p^b) . s_t
//   <= max(0, (p^a - p^b) . (u_b - u_a)) / 4 + max(|p^a|, |p^b|) w^2 / 8.
// So d_t(R) >= -penalty, penalty = R_max times that, and since the COR
// mass is at most 1 (uncapped: total mass 1), weak duality at rho_t gives
//   min-form value(rho_t, omega) >= (1 - t) v^a + t v^b - penalty
// for every omega in W, which is what the level test needs (cell_solver.h:
// affine cells): the ends' values are raised by the penalty. The penalty
// vanishes to second order where the duals of the two ends agree to O(w),
// i.e. the optimal basis does not change across the cell; where it does,
// the bound is still valid, only looser.
//
// Units: the duals' position part p is scale-free (cost and position are
// both scaled by the frame's L), so the penalty comes out in metres with
// R_max in metres.
// Rounding: the dot products and norms take a few operations each on
// numbers of size |p| <= P; the result is raised by a relative 64 eps and an
// absolute 16 eps P R_max, which covers them and the turned frame's rounding
// (u_b and p^b from cos/sin within an ulp).

#include "mechanics/support_set.h"

#include <Eigen/Core>

namespace pullbounds::solve::cells_detail {

// frame_a, frame_b: the two ends' contact frames; pa, pb: the position
// parts (pi1, pi2) of the duals, each in its own end's frame; r_max: the
// largest |x_r| over the level's omega range, metres; w: the cell's width,
// radians; axis_sign: +1 when x_r > 0 (omega < 0), -1 otherwise. Returns
// the penalty in metres (>= 0).
double cor_interpolation_penalty(const mechanics::ContactFrame& frame_a, const mechanics::ContactFrame& frame_b,
                                 const Eigen::Vector2d& pa, const Eigen::Vector2d& pb, double r_max, double w,
                                 double axis_sign);

}  // namespace pullbounds::solve::cells_detail
