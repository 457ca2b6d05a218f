// Timing harness of the runtime library (never a timed unit test): bound
// propagation along a 100-segment path (propagate_100_us: the default
// Rates::Certified, exact flow; propagate_fits_100_us: Rates::Fits,
// Dormand-Prince), planning. Prints a table and, last, one JSON
// line. Goals: propagate_100_us < 50; plan_contact_ms < 20 and
// plan_all_ms < 200.
#include "geometry/random.h"
#include "pullbounds/planner.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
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

namespace {
int run_bench(const std::string& table_path);
}  // namespace

int main(int argc, char** argv) {
  std::string table_path = std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: pullbounds-runtime-bench [TABLE]\n"
          "Runtime speed on this machine (propagation, planning): a table, then one JSON line.\n"
          "  TABLE   the table to plan with (default tables/acrylic.h5)\n"
          "  env PULLBOUNDS_BENCH_TOL   propagation tolerance, rad (default the library's)\n"
          "exit 0 after printing; 1 on an error; 2 on a usage error\n");
      return 0;
    }
    if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "pullbounds-runtime-bench: unknown option %s (see --help)\n", a.c_str());
      return 2;
    }
    table_path = a;
  }
  try {
    return run_bench(table_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pullbounds-runtime-bench: error: %s\n", e.what());
    return 1;
  }
}

namespace {
int run_bench(const std::string& table_path) {
  const Table t = Table::open(table_path);
  const std::string object = t.objects().front().name;
  // Timed: the default (Rates::Certified, exact flow); the accuracy check and
  // a second timing: Rates::Fits (Dormand-Prince at the tolerance).
  PropagationOptions certified, options;
  options.rates = Rates::Fits;
  if (const char* tol = std::getenv("PULLBOUNDS_BENCH_TOL")) {
    options.tolerance = std::atof(tol);
    if (!(options.tolerance > 0.0 && options.tolerance < 1.0))
      throw std::invalid_argument("PULLBOUNDS_BENCH_TOL must be in (0, 1) rad");
  }
  std::vector<double> per_path_us, per_path_fits_us;
  int not_contained = 0;
  double worst_widening = 0.0;
  long steps = 0, pieces = 0;
  int paths = 0;
  double sink = 0.0;
  for (size_t k = 0; k < t.objects().front().contacts.size(); ++k) {
    const BoundPropagator c(t.curves(object, k, "fraction_0.25"));
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      const auto path = planner_like_path(seed);
      const double theta0 = path.front().heading - M_PI + 0.5;  // 0.5 rad off the stable pose
      std::vector<double> runs, runs_fits;
      for (int rep = 0; rep < 25; ++rep) {
        auto t0 = Clock::now();
        const auto b = c.propagate({0, 0}, {theta0, theta0}, path, certified);
        runs.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        sink += b.final_bounds().width();
        t0 = Clock::now();
        const auto f = c.propagate({0, 0}, {theta0, theta0}, path, options);
        runs_fits.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        sink += f.final_bounds().width();
        if (rep == 0) steps += f.steps;
        if (rep == 0) pieces += b.steps;
      }
      per_path_us.push_back(median(runs));
      per_path_fits_us.push_back(median(runs_fits));
      // Accuracy against a 1e-12 reference: containment and widening.
      PropagationOptions fine = options;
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
  const double med_fits = median(per_path_fits_us);
  std::printf("%-34s %d paths (8 contacts x 20): median %.1f us, max %.1f us, %.1f pieces per path "
              "(checksum %.3f)\n",
              "propagate 100 segments, certified", paths, med, worst, static_cast<double>(pieces) / paths, sink);
  std::printf("%-34s K = %d: median %.1f us, %.1f RK steps per path\n", "propagate 100 segments, fits",
              t.curves(object, 0, "fraction_0.25").upper.order(), med_fits, static_cast<double>(steps) / paths);
  std::printf("%-34s tolerance %.0e: final interval contains the 1e-12 solution on %d of %d paths, "
              "widened by at most %.2e rad\n",
              "propagation accuracy (fits)", options.tolerance, paths - not_contained, paths, worst_widening);
  // Planning: seeded start/goal pairs in the 0.91 m x 0.61 m workspace, as
  // the experiment draws them; one DDP solve per contact (one turning radius)
  // and the full plan over all contacts and radii.
  const PullPlanner planner(t, object, "fraction_0.25");
  geometry::Random prng(99);
  std::vector<double> one_ms, all_ms, all_parallel_ms, iters, radii_ms;
  PlannerOptions single;
  single.turning_radii = {0.1};
  for (int pair = 0; pair < 12; ++pair) {
    const ObjectPose s0{prng.uniform(0.1, 0.81), prng.uniform(0.1, 0.51), prng.uniform(-M_PI, M_PI)};
    const double r = prng.uniform(0.15, 0.45), a = prng.uniform(-M_PI, M_PI);
    const ObjectPose g0{std::min(0.81, std::max(0.1, s0.x + r * std::cos(a))),
                        std::min(0.51, std::max(0.1, s0.y + r * std::sin(a))), prng.uniform(-M_PI, M_PI)};
    for (size_t k = 0; k < planner.contacts(); ++k) {
      const auto c = planner.plan_contact(k, s0, g0, Workspace{0.91, 0.61}, single);
      one_ms.push_back(c.milliseconds);
      iters.push_back(c.ddp.iterations);
    }
    PlannerOptions serial;
    serial.threads = 1;
    const Plan full = planner.plan(s0, g0, Workspace{0.91, 0.61}, serial);
    all_ms.push_back(full.milliseconds);
    all_parallel_ms.push_back(planner.plan(s0, g0, Workspace{0.91, 0.61}).milliseconds);
    for (const auto& c : full.candidates) radii_ms.push_back(c.milliseconds);
  }
  const double one_med = median(one_ms), all_med = median(all_ms);
  std::printf("%-34s N = 100, %zu (pair, contact) solves: median %.2f ms, max %.2f ms, median %.0f DDP iterations\n",
              "plan one contact (one radius)", one_ms.size(), one_med, *std::max_element(one_ms.begin(), one_ms.end()),
              median(iters));
  std::printf("%-34s N = 100, %zu (pair, contact) plans: median %.2f ms, max %.2f ms\n",
              "plan one contact (three radii)", radii_ms.size(), median(radii_ms),
              *std::max_element(radii_ms.begin(), radii_ms.end()));
  std::printf("%-34s %zu pairs, 8 contacts x 3 radii: median %.1f ms, max %.1f ms\n", "plan all contacts (1 thread)",
              all_ms.size(), all_med, *std::max_element(all_ms.begin(), all_ms.end()));
  std::printf("%-34s %zu pairs, %u threads: median %.1f ms, max %.1f ms\n", "plan all contacts (all cores)",
              all_parallel_ms.size(), std::max(1u, std::thread::hardware_concurrency()), median(all_parallel_ms),
              *std::max_element(all_parallel_ms.begin(), all_parallel_ms.end()));
  std::printf("{\"propagate_100_us\": %.1f, \"propagate_100_us_max\": %.1f, \"propagate_fits_100_us\": %.1f, "
              "\"pieces_per_path\": %.1f, \"rk_steps_per_path\": %.1f, "
              "\"not_contained\": %d, \"widening_rad\": %.2e, \"plan_contact_ms\": %.2f, \"plan_contact_3radii_ms\": %.2f, \"plan_all_ms\": %.1f, \"plan_all_parallel_ms\": %.1f}\n",
              med, worst, med_fits, static_cast<double>(pieces) / paths, static_cast<double>(steps) / paths, not_contained, worst_widening, one_med, median(radii_ms),
              all_med, median(all_parallel_ms));
  return 0;
}
}  // namespace
