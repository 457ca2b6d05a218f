#pragma once
// Distance to convergence (docs/theory.md §5, the paper's Table I): pull in a straight
// line starting at deviation rho = 90 degrees and integrate rho' = gamma(rho)
// (gamma an upper or lower bound curve, rad per metre) until rho <= 1 degree;
// the distance pulled is the figure, in metres.
//
// Integration: the runtime's adaptive Dormand-Prince 5(4) in chunks; the
// chunk that crosses the stopping angle is bisected on its length (each trial
// a fresh adaptive integration from the chunk start) to 1e-12 m. If rho stops
// decreasing (gamma >= 0 somewhere on the way: the bound never brings the
// object back) or max_distance is reached, the result is "not converged".

#include <functional>
#include <string>
#include <vector>

namespace pullbounds::experiments {

struct ConvergenceOptions {
  double start = 1.5707963267948966;   // rad (90 degrees)
  double stop = 0.017453292519943295;  // rad (1 degree)
  double tolerance = 1e-11;            // rad, local error per integrator step
  double max_distance = 100.0;         // m
};

enum class ConvergenceStatus {
  Converged,        // rho reached the stopping angle; distance is the figure
  Stalls,           // rho stops decreasing (gamma >= 0 on the way): never converges
  DistanceLimit,    // still above the stopping angle at max_distance
};
const char* to_string(ConvergenceStatus status);  // "converged", "stalls", "distance_limit"

struct ConvergenceDistance {
  ConvergenceStatus status = ConvergenceStatus::DistanceLimit;
  double distance = 0;  // m; the distance reached when not converged
  std::string message;  // why not converged (empty when converged)
  bool usable() const { return status == ConvergenceStatus::Converged; }
};

ConvergenceDistance distance_to_converge(const std::function<double(double)>& gamma,
                                         const ConvergenceOptions& options = {});

// The same with the flow given instead of the rate: advance(rho, length) is
// rho after pulling `length` metres (e.g. LinearBound::advance, exact);
// options.tolerance is then not used.
ConvergenceDistance distance_to_converge_flow(const std::function<double(double, double)>& advance,
                                              const ConvergenceOptions& options = {});

// Piecewise-linear interpolation of samples (rho ascending, same length);
// outside [rho.front(), rho.back()] the end value is held.
std::function<double(double)> linear_interpolant(std::vector<double> rho, std::vector<double> values);

}  // namespace pullbounds::experiments
