// Timing harness of the runtime library (never a timed unit test): bound
// propagation along a 100-segment path. Prints a table and, last, one JSON
// line. Goal (issue 6): propagate_100_us < 50.
#include "geometry/random.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using namespace pullbounds;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// A pull like the planner's: 100 segments of 1 cm, heading a random walk.
std::vector<Segment> planner_like_path(uint64_t seed) {
  geometry::Random rng(seed);
  std::vector<Segment> path;
  double heading = rng.uniform(-M_PI, M_PI);
  for (int i = 0; i < 100; ++i) {
    heading += rng.uniform(-0.25, 0.25);
    path.push_back({0.01, heading});
  }
  return path;
}

}  // namespace

int main() {
  const Table t = Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  const std::string object = t.objects().front().name;
  PropagationOptions options;
  if (const char* tol = std::getenv("PULLBOUNDS_BENCH_TOL")) options.tolerance = std::atof(tol);
  std::vector<double> per_path_us;
  int not_contained = 0;
  double worst_widening = 0.0;
  int steps = 0, paths = 0;
  double sink = 0.0;
  for (size_t k = 0; k < t.objects().front().contacts.size(); ++k) {
    const BoundPropagator c(t.curves(object, k, "fraction_0.25"));
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      const auto path = planner_like_path(seed);
      const double theta0 = path.front().heading - M_PI + 0.5;  // 0.5 rad off the stable pose
      std::vector<double> runs;
      for (int rep = 0; rep < 25; ++rep) {
        const auto t0 = Clock::now();
        const auto b = c.propagate({0, 0}, {theta0, theta0}, path, options);
        runs.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        sink += b.final_bounds().width();
        if (rep == 0) steps += b.steps;
      }
      per_path_us.push_back(median(runs));
      // Accuracy against a 1e-12 reference: containment and widening.
      PropagationOptions fine;
      fine.tolerance = 1e-12;
      const auto ref = c.propagate({0, 0}, {theta0, theta0}, path, fine).final_bounds();
      const auto got = c.propagate({0, 0}, {theta0, theta0}, path, options).final_bounds();
      if (got.upper < ref.upper || got.lower > ref.lower) ++not_contained;
      worst_widening = std::max({worst_widening, got.upper - ref.upper, ref.lower - got.lower});
      ++paths;
    }
  }
  const double med = median(per_path_us);
  const double worst = *std::max_element(per_path_us.begin(), per_path_us.end());
  std::printf("%-34s %d paths (8 contacts x 20), K = %d: median %.1f us, max %.1f us, %.1f RK steps per path "
              "(checksum %.3f)\n",
              "propagate 100 segments (acrylic)", paths, t.curves(object, 0, "fraction_0.25").upper.order(), med, worst,
              static_cast<double>(steps) / paths, sink);
  std::printf("%-34s tolerance %.0e: final interval contains the 1e-12 solution on %d of %d paths, "
              "widened by at most %.2e rad\n",
              "propagation accuracy", options.tolerance, paths - not_contained, paths, worst_widening);
  std::printf("{\"propagate_100_us\": %.1f, \"propagate_100_us_max\": %.1f, \"rk_steps_per_path\": %.1f, "
              "\"not_contained\": %d, \"widening_rad\": %.2e}\n",
              med, worst, static_cast<double>(steps) / paths, not_contained, worst_widening);
  return 0;
}
