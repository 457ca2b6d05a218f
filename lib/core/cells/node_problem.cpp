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

}  // namespace pullbounds::solve::cells_detail
