#include "solve/cor_breakpoints.h"

#include <algorithm>

namespace pullbounds::solve {

std::vector<double> cor_breakpoints(const FrameProblem& fp, double lo, double hi) {
  std::vector<double> out;
  for (const auto& poly : fp.set->cor_region) {
    const auto& v = poly.vertices;
    for (size_t i = 0, n = v.size(); i < n; ++i) {
      const geometry::Vec2 p = fp.frame.to_frame(v[i]), q = fp.frame.to_frame(v[(i + 1) % n]);
      if ((p.y() > 0) == (q.y() > 0)) continue;
      const double t = p.x() + (0.0 - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
      if (t == 0.0) continue;
      const double omega = -1.0 / t;
      if (omega > lo && omega < hi) out.push_back(omega);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace pullbounds::solve
