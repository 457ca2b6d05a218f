#include "solve/outer_envelope.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pullbounds::solve {

OuterEnvelope outer_envelope(const mechanics::OuterSet& set, const std::vector<double>& rho,
                             const std::vector<double>& inner_lo, const std::vector<double>& inner_hi,
                             const std::vector<BoundStatus>& inner_status, const OuterOptions& options) {
  const size_t n = rho.size();
  if (n < 2 || inner_lo.size() != n || inner_hi.size() != n || inner_status.size() != n)
    throw std::invalid_argument("outer_envelope: need >= 2 nodes and one inner value per node");
  for (size_t j = 0; j + 1 < n; ++j)
    if (!(rho[j + 1] > rho[j]) || !(rho[j + 1] - rho[j] < 0.5 * M_PI))
      throw std::invalid_argument("outer_envelope: rho must increase in steps < pi/2");
  OuterEnvelope e;
  e.lower.assign(n - 1, 0.0);
  e.upper.assign(n - 1, 0.0);
  e.status.assign(n - 1, BoundStatus::Ok);
  OuterSolver solver(options);
  for (size_t c = 0; c + 1 < n; ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j : {c, c + 1})
      if (inner_status[j] == BoundStatus::Ok) {
        lo = std::min(lo, inner_lo[j]);
        hi = std::max(hi, inner_hi[j]);
      }
    if (!(lo <= hi)) lo = hi = 0.0;  // no inner value: any start is valid
    const OuterResult r = solver.solve(set, rho[c], rho[c + 1], lo, hi);
    e.status[c] = r.status;
    e.lower[c] = r.outer_lo;
    e.upper[c] = r.outer_hi;
    e.evaluations += r.evaluations;
    if (r.status == BoundStatus::Failed && e.message.empty()) e.message = r.message;
  }
  return e;
}

}  // namespace pullbounds::solve
