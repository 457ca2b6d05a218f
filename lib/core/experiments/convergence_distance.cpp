#include "experiments/convergence_distance.h"

#include "pullbounds_internal/dormand_prince.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pullbounds::experiments {

const char* to_string(ConvergenceStatus status) {
  switch (status) {
    case ConvergenceStatus::Converged: return "converged";
    case ConvergenceStatus::Stalls: return "stalls";
    case ConvergenceStatus::DistanceLimit: return "distance_limit";
  }
  return "?";
}

ConvergenceDistance distance_to_converge(const std::function<double(double)>& gamma,
                                         const ConvergenceOptions& o) {
  const double hint = 0.001;
  return distance_to_converge_flow(
      [&](double from, double length) {
        double h = hint;
        return integrate_autonomous(gamma, from, length, o.tolerance, h, 10000000);
      },
      o);
}

ConvergenceDistance distance_to_converge_flow(const std::function<double(double, double)>& advance,
                                              const ConvergenceOptions& o) {
  if (!(o.start > o.stop)) throw std::invalid_argument("distance_to_converge: start must exceed stop");
  ConvergenceDistance out;
  double s = 0.0, rho = o.start, chunk = 0.005;
  while (s < o.max_distance) {
    const double next = advance(rho, chunk);
    if (next > o.stop) {
      if (!(next < rho)) {
        out.status = ConvergenceStatus::Stalls;
        out.distance = s;
        out.message = "rho stops decreasing at " + std::to_string(rho) + " rad (gamma >= 0 there)";
        return out;
      }
      s += chunk;
      rho = next;
      chunk = std::min(2.0 * chunk, 0.5);
      continue;
    }
    // The crossing is inside this chunk: bisect its length.
    double lo = 0.0, hi = chunk;
    while (hi - lo > 1e-12 * (1.0 + s)) {
      const double mid = 0.5 * (lo + hi);
      (advance(rho, mid) > o.stop ? lo : hi) = mid;
    }
    out.status = ConvergenceStatus::Converged;
    out.distance = s + hi;
    return out;
  }
  out.status = ConvergenceStatus::DistanceLimit;
  out.distance = s;
  out.message = "did not reach the stopping angle within " + std::to_string(o.max_distance) + " m";
  return out;
}

std::function<double(double)> linear_interpolant(std::vector<double> rho, std::vector<double> values) {
  if (rho.size() != values.size() || rho.size() < 2) throw std::invalid_argument("linear_interpolant: bad samples");
  for (size_t i = 1; i < rho.size(); ++i)
    if (!(rho[i] > rho[i - 1])) throw std::invalid_argument("linear_interpolant: rho must be increasing");
  return [rho = std::move(rho), values = std::move(values)](double r) {
    if (r <= rho.front()) return values.front();
    if (r >= rho.back()) return values.back();
    const size_t j = static_cast<size_t>(std::upper_bound(rho.begin(), rho.end(), r) - rho.begin());
    const double t = (r - rho[j - 1]) / (rho[j] - rho[j - 1]);
    return values[j - 1] + t * (values[j] - values[j - 1]);
  };
}

}  // namespace pullbounds::experiments
