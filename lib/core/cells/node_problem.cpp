#include "cells/node_problem.h"

namespace pullbounds::solve::cells_detail {

// Declared and documented in cells/node_problem.h.
__attribute__((target_clones("avx512f", "avx2", "default")))
void lifted_moment_pass(const double* __restrict x1, const double* __restrict x2, const double* __restrict lift,
                        const double* __restrict floor_radius, int n, double w, double sign, double up, double roundoff,
                        double* __restrict cost, double* __restrict dcost) {
  for (int j = 0; j < n; ++j) {
    const mechanics::MomentValue m = mechanics::moment(x1[j], x2[j], w);
    const double g = m.g, dg = m.dg;
    const double shifted = g + up * lift[j];     // g + lift, or g - lift (up * lift is exact)
    const double floor = up * floor_radius[j];   // r, or -r (when used)
    // upper: shifted < r; lower: shifted > -r, i.e. -shifted < r (negation is exact).
    const bool use_floor = up * shifted < floor_radius[j];
    const double G = (use_floor ? floor : shifted) + roundoff;
    cost[j] = sign * G;
    dcost[j] = sign * (use_floor ? 0.0 : dg);
  }
}

namespace {

// lift_pass's loop; kFirst: the outputs are written, not raised.
template <bool kFirst>
inline __attribute__((always_inline)) void lift_pass_body(
    const double* __restrict xlo, const double* __restrict xhi, const double* __restrict ylo,
    const double* __restrict yhi, const double* __restrict zeroth_distance, const double* __restrict radius, int n,
    const LiftSegments& seg, double* __restrict lift, double* __restrict floor_radius) {
  // A gap above 1e150 is clamped there (a lower bound still) so that its
  // square cannot overflow; the box coordinates are O(1) (scaled frame).
  constexpr double kGapCap = 1e150;
  const double down = 1.0 - 4.0 * std::numeric_limits<double>::epsilon();
  const double w2 = seg.width * seg.width;
  const double pos0 = seg.pos0, pos1 = seg.pos1, neg0 = seg.neg0, neg1 = seg.neg1;
  // Locals, not seg's members: the outputs are written through pointers that
  // could alias seg, which would keep the loop from vectorising (20% slower).
  const double pos_on = seg.has_pos ? 1.0 : 0.0, neg_on = seg.has_neg ? 1.0 : 0.0;
  for (int i = 0; i < n; ++i) {
    const double dy = std::max(std::max(ylo[i], -yhi[i]), 0.0);
    const double dxp = std::min(std::max(std::max(pos0 - xhi[i], xlo[i] - pos1), 0.0), kGapCap);
    const double dxn = std::min(std::max(std::max(neg0 - xhi[i], xlo[i] - neg1), 0.0), kGapCap);
    const double dp = pos_on > 0.0 ? std::sqrt(dxp * dxp + dy * dy) * down : kInf;
    const double dn = neg_on > 0.0 ? std::sqrt(dxn * dxn + dy * dy) * down : kInf;
    const double D = std::min(dp, dn);
    const double r = radius[i];
    const bool zeroth = D < zeroth_distance[i];
    // r = 0: no lift (u = 0, not 0 / 0); D = 0 < zeroth_distance: zeroth (the
    // infinite M2 is not used); D = inf: u = 0, M2 = r.
    const double u = r > 0.0 ? r / D : 0.0;
    const double M2 = r * mechanics::moment_curvature_factor(u);
    const double l = zeroth ? 0.0 : M2 * w2 / 8.0;
    lift[i] = kFirst ? l : std::max(lift[i], l);
    floor_radius[i] = zeroth ? r : (kFirst ? -kInf : floor_radius[i]);
  }
}

}  // namespace

// Declared and documented in cells/node_problem.h.
__attribute__((target_clones("avx512f", "avx2", "default")))
void lift_pass(const double* __restrict xlo, const double* __restrict xhi, const double* __restrict ylo,
               const double* __restrict yhi, const double* __restrict zeroth_distance,
               const double* __restrict radius, int n, const LiftSegments& seg, bool first, double* __restrict lift,
               double* __restrict floor_radius) {
  if (first) {
    lift_pass_body<true>(xlo, xhi, ylo, yhi, zeroth_distance, radius, n, seg, lift, floor_radius);
  } else {
    lift_pass_body<false>(xlo, xhi, ylo, yhi, zeroth_distance, radius, n, seg, lift, floor_radius);
  }
}

}  // namespace pullbounds::solve::cells_detail
