#include "support/cor_probe.h"

#include "support/cor_oracle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>

namespace pullbounds::testing {

double beyond(double omega) { return 4 * 1e-10 + 1e-9 * std::abs(omega); }

// Probes the oracle beyond both ends: points just beyond (the steepest spot
// of a step sits there) and random points out to the bracket end.
void probe(const mechanics::SupportSet& set, double rho, double lo, double hi, std::mt19937_64& rng,
           int random_probes, Verdict& v, const std::string& what, int grid_probes, const std::vector<double>& extra) {
  const CorOracle oracle(set, rho);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int side = 0; side < 2; ++side) {
    const bool upper = side == 1;
    const double end = upper ? hi : lo;
    const double edge = upper ? oracle.bracket_hi() : oracle.bracket_lo();
    const double start = end + (upper ? 1.0 : -1.0) * beyond(end);
    if (upper ? start >= edge : start <= edge) continue;  // nothing left beyond the end
    std::vector<double> omegas{start, end + (upper ? 1.0 : -1.0) * (1e-6 + 1e-6 * std::abs(end)), edge};
    for (int k = 0; k < random_probes; ++k) omegas.push_back(start + u(rng) * (edge - start));
    for (int k = 1; k < grid_probes; ++k) omegas.push_back(start + (edge - start) * k / grid_probes);
    omegas.insert(omegas.end(), extra.begin(), extra.end());
    for (double w : omegas) {
      if (upper ? !(w > start - 1e-300 && w <= edge) : !(w < start + 1e-300 && w >= edge)) continue;
      const std::optional<double> m = oracle.extreme(w, upper);
      ASSERT_TRUE(m.has_value()) << what << ": oracle found the class empty";
      ++v.probes;
      const bool feasible_sign = upper ? *m >= 0.0 : *m <= 0.0;
      if (feasible_sign) {
        ++v.unsafe;
        const double by = std::abs(w - end);
        if (by > v.worst) v.worst = by;
        if (v.first.empty()) {
          char buf[256];
          std::snprintf(buf, sizeof buf, " rho %.17g: %s %.12g, oracle %s(%.12g) = %.3g", rho,
                        upper ? "omega_hi" : "omega_lo", end, upper ? "m_max" : "m_min", w, *m);
          v.first = what + buf;
        }
      }
    }
  }
}

}  // namespace pullbounds::testing
