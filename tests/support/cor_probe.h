#pragma once
// The soundness probe of the solver tests: the independent oracle
// (cor_oracle.h) asked at omegas beyond a claimed interval's ends, where no
// distribution of the class may be feasible. A feasible sign there (m_max >=
// 0 beyond omega_hi, m_min <= 0 beyond omega_lo) is an unsafe bound.

#include "mechanics/support_set.h"

#include <random>
#include <string>
#include <vector>

namespace pullbounds::testing {

struct Verdict {
  long probes = 0, unsafe = 0;
  double worst = 0.0;  // rad/m beyond the reported end
  std::string first;   // the first unsafe probe, described
};

// Distance beyond an end at which the oracle is consulted: a 1e-10 end
// tolerance four times over and 1e-9 relative (the frame's rounding).
double beyond(double omega);

// Probes beyond both ends of [lo, hi] at rho: just beyond (where the
// steepest spot of a step sits), 1e-6 further, the bracket's end,
// `random_probes` random points and `grid_probes` - 1 evenly spaced ones out
// to the bracket's end, and every omega of `extra` that lies beyond.
void probe(const mechanics::SupportSet& set, double rho, double lo, double hi, std::mt19937_64& rng,
           int random_probes, Verdict& v, const std::string& what, int grid_probes = 0,
           const std::vector<double>& extra = {});

}  // namespace pullbounds::testing
