#pragma once
// The omega range an affine level's lifts are computed for
// (CellOptions::levels_per_lift, cell_solver.cpp's affine levels); internal
// to lib/core/cells.
//
// Levels y_0 < ... < y_n-1 below y_max (y = sigma omega: sigma = +1 for the
// upper side, -1 for the lower) are taken top down; level k needs lifts that
// hold on its interval W_k = [y_k, y_k+1] (y_n = y_max), in omega the interval
// between sigma y_k and sigma y_k+1. A level whose interval the current lifts
// cover reuses them; otherwise the lifts are computed for the union of W_k and
// the intervals of the group - 1 levels below it, so that those reuse them.
// Lifts computed for a range hold on every part of it (cell_solver.h,
// levels_per_lift), so covering W_k is all that soundness needs.

#include "cells/cell_detail.h"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pullbounds::solve::cells_detail {

struct LiftRange {
  double lo = kInf, hi = -kInf;  // rad/m; empty until set
  bool covers(double from, double to) const { return from >= lo && to <= hi; }
};

// The range for level k and its group: [y_low, y_k+1] in y, y_low the level
// max(0, k - group + 1), as an omega interval. Requires k < level.size(),
// level sorted increasing and below ymax, group >= 1.
inline LiftRange group_lift_range(const std::vector<double>& level, double ymax, size_t k, int group, double sigma) {
  const size_t low = k + 1 >= static_cast<size_t>(group) ? k + 1 - static_cast<size_t>(group) : 0;
  const double y_low = level[low], y_high = k + 1 < level.size() ? level[k + 1] : ymax;
  return {std::min(sigma * y_low, sigma * y_high), std::max(sigma * y_low, sigma * y_high)};
}

}  // namespace pullbounds::solve::cells_detail
