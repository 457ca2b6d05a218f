// pullbounds-bench: solver speed on this machine (make bench). Prints a table,
// then, as its last line, one JSON object with the keys:
// speedup_n600, speedup_n2500, speedup_fraction_n600 (the paper's Algorithm 1
// as published, without the covering proof of omega_cover.h, against the fast
// solver with it: what a proven bound costs here against what the paper's
// unproven one costs), fraction_over_exact
// (fast fraction-0.5 time / fast exact time on the same ~600 points; the
// fast times of a ratio are measured interleaved, see time_fast),
// growth_4n, mit_sweep_seconds (point solves only, the protocol's 201 rho),
// evals_per_bound (LP solves on all the points; a fresh solver's coarse
// start, on every 8th point, is counted apart in
// BoundResult::coarse_evaluations), mit_certified_sweep_seconds (what the table sweep pays:
// points on the dense check grid plus every certified cell, rho in [-pi, 0]
// solved and the rest mirrored, sweep/half_turn.h; so is mit_sweep_seconds), fourier_eval_ns,
// online_curve_ms_exact / _fraction (201 rho of ~600 points through
// online::Object on all cores).
// outer_over_inner_sweep: the outer cells of the continuous object (docs/theory.md
// §10, solve::outer_cells as the sweep makes them for fit.dominate = outer: one
// cell per step of the 201-rho grid, split next to the zeros of sin (on the
// whole grid: the sweep's half turn halves both terms alike), root
// tolerance sweep::kTableOuterTolerance) against the inner sweep of the
// same curves (point solves plus certified cells on that grid), acrylic plate
// (75 x 50 mm, 2 mm grid), contact at the top edge's inset midpoint, exact and
// fraction 0.25, one thread, measured in this run; inner_cells_seconds and
// outer_cells_seconds are its two terms (the ratio alone falls when the
// inner cells get slower).
// `pullbounds-bench --quick` skips the certified MIT sweep (minutes).
#include "config/config.h"
#include "pullbounds/fourier.h"
#include "geometry/discretize.h"
#include "geometry/shapes.h"
#include "model/object_model.h"
#include "online/online_object.h"
#include "outer/outer_cells.h"
#include "cells/cell_solver.h"
#include "solve/fast_solver.h"
#include "outer/outer_envelope.h"
#include "solve/reference_solver.h"
#include "sweep/sweep.h"

#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace pullbounds;
using Clock = std::chrono::steady_clock;

namespace {
constexpr double kTolerance = 1e-7;  // both solvers at the reference's tolerance for the ratios
const std::vector<double> kRho{-2.6, -1.7, -0.9, -0.35, 0.35, 0.9, 1.7, 2.6};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// rect1 (90 mm square), contact on the outline, press-pull CoP, grid h.
mechanics::SupportSet rect1(double h, const mechanics::BoundClass& bc) {
  const geometry::Region r{geometry::rectangle(0.09, 0.09)};
  const geometry::Vec2 contact = geometry::point_at_arc_length(r[0], 0.036);
  const geometry::Vec2 cop = (2.0 / 3.0) * geometry::area_centroid(r) + (1.0 / 3.0) * contact;
  return mechanics::make_support_set(geometry::discretize_support(r, h), r, contact, cop, bc, {});
}

// Seconds per cold bound pair of each set: for every rho, `rounds` rounds
// that each time `repeats` fresh solves of every set in turn; a set's time
// at a rho is its fastest round, its time the median over kRho. Interleaved
// so that the sets of a ratio see the same machine (this 2-core machine's
// speed drifts by tens of percent over seconds).
std::vector<double> time_fast(const std::vector<const mechanics::SupportSet*>& sets, int repeats, int rounds = 5) {
  std::vector<std::vector<double>> per_rho(sets.size());
  for (double rho : kRho) {
    std::vector<double> best(sets.size(), 1e300);
    for (int round = 0; round < rounds; ++round)
      for (size_t k = 0; k < sets.size(); ++k) {
        solve::FastSolver f(solve::FastOptions{kTolerance});
        f.solve(*sets[k], rho);  // warm-up allocation
        const auto t0 = Clock::now();
        for (int i = 0; i < repeats; ++i) {
          solve::FastSolver g(solve::FastOptions{kTolerance});
          g.solve(*sets[k], rho);
        }
        best[k] = std::min(best[k], std::chrono::duration<double>(Clock::now() - t0).count() / repeats);
      }
    for (size_t k = 0; k < sets.size(); ++k) per_rho[k].push_back(best[k]);
  }
  std::vector<double> t;
  for (auto& v : per_rho) t.push_back(median(v));
  return t;
}

double time_reference(const mechanics::SupportSet& s) {
  std::vector<double> t;
  for (double rho : kRho) {
    const auto t0 = Clock::now();
    solve::ReferenceOptions options{kTolerance};
    options.cover = false;  // the paper's Algorithm 1 as published: the baseline
    solve::solve_reference(s, rho, options);
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return median(t);
}
}  // namespace

int main(int argc, char** argv) {
  std::string mit = std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/mit.yaml";
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: pullbounds-bench [--quick] [MIT_CONFIG]\n"
          "Solver speed on this machine: a table, then one JSON line of figures.\n"
          "  --quick      skip the certified MIT sweep (it takes minutes)\n"
          "  MIT_CONFIG   the MIT protocol config (default configs/mit.yaml)\n"
          "exit 0 after printing; 1 on an error; 2 on a usage error\n");
      return 0;
    }
    if (a == "--quick")
      quick = true;
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "pullbounds-bench: unknown option %s (see --help)\n", a.c_str());
      return 2;
    } else
      mit = a;
  }
  // The allocator keeps what is freed (no trimming of the heap top, no
  // mmap for large blocks): a cold pair is timed with a fresh solver per
  // solve, and otherwise each fresh solver may fault its pages in again
  // after the last one's memory went back to the kernel, depending on the
  // heap's state (measured at 2597 points: 81-88 us per exact pair with
  // these settings, 220-230 us without, 85-220 us in one run). The figures
  // are the solver's own cost; a program that makes a solver per call pays
  // that allocation too (reuse one: sweeps and online::Object do).
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  try {
  const mechanics::BoundClass exact{mechanics::ClassKind::Exact, 1.0}, half{mechanics::ClassKind::Fraction, 0.5};
  // h = 3.9 mm gives ~600 points, h = 1.85 mm ~2500.
  const auto s600 = rect1(0.0039, exact), s2500 = rect1(0.00185, exact), f600 = rect1(0.0039, half);
  const auto s2400 = rect1(0.0039 / 2, exact);
  std::printf("%-28s %8s %14s %14s %9s\n", "case", "points", "reference s", "fast s", "ratio");
  struct Row {
    const char* name;
    const mechanics::SupportSet* set;
    double ref, fast;
  };
  std::vector<Row> rows{{"exact, rect1 ~600", &s600, 0, 0}, {"exact, rect1 ~2500", &s2500, 0, 0},
                        {"fraction 0.5, rect1 ~600", &f600, 0, 0}};
  std::vector<const mechanics::SupportSet*> timed;
  for (const auto& r : rows) timed.push_back(r.set);
  const std::vector<double> fast = time_fast(timed, 20);
  for (size_t k = 0; k < rows.size(); ++k) {
    Row& r = rows[k];
    r.ref = time_reference(*r.set);
    r.fast = fast[k];
    std::printf("%-28s %8zu %14.3e %14.3e %9.1f\n", r.name, r.set->points.size(), r.ref, r.fast, r.ref / r.fast);
  }
  const std::vector<double> growth = time_fast({&s600, &s2400}, 20);
  const double fast_n = growth[0], fast_4n = growth[1];
  std::printf("%-28s %8zu -> %zu: %.3e s -> %.3e s, growth %.2f\n", "fast growth at 4N", s600.points.size(),
              s2400.points.size(), fast_n, fast_4n, fast_4n / fast_n);

  // Runtime: one alpha_hat evaluation (value and derivative) at K = 30.
  FourierSeries series;
  for (int k = 0; k <= 30; ++k) {
    series.a.push_back(1.0 / (1 + k));
    series.b.push_back(k == 0 ? 0.0 : -0.5 / k);
  }
  const int n_evals = 2000000;
  double sink = 0.0;
  const auto te = Clock::now();
  for (int i = 0; i < n_evals; ++i) {
    const auto v = series.evaluate(-3.1 + 6.2 * (i % 1000) / 1000.0);
    sink += v.value + v.derivative;
  }
  const double ns_per_eval = std::chrono::duration<double, std::nano>(Clock::now() - te).count() / n_evals;
  std::printf("%-28s K = 30: %.1f ns per value+derivative (checksum %.3f)\n", "Fourier evaluation", ns_per_eval, sink);

  // Online bounds: a whole 201-rho curve of rect1 (~600 points)
  // through online::Object, all cores, median of 7 runs.
  double online_ms[2];
  {
    const geometry::Region r{geometry::rectangle(0.09, 0.09)};
    online::ObjectOptions oo;
    oo.grid_spacing = 0.0039;
    oo.cop = online::CopChoice::press_pull(1.0 / 3.0);
    const online::Object object({r[0].vertices}, oo);
    const geometry::Vec2 contact = geometry::point_at_arc_length(r[0], 0.036);
    const std::vector<double> rho = online::uniform_rho(201);
    for (int c = 0; c < 2; ++c) {
      std::vector<double> t;
      for (int rep = 0; rep < 7; ++rep) {
        const auto t0 = Clock::now();
        const auto b = object.bounds(contact, rho, c == 0 ? exact : half);
        t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!b.feasible()) throw std::runtime_error("online bench: the class is empty");
      }
      online_ms[c] = median(t);
    }
    std::printf("%-28s %zu points x 201 rho on %d threads: exact %.1f ms, fraction 0.5 %.1f ms\n",
                "online curve", object.support_points().size(), omp_get_max_threads(), online_ms[0], online_ms[1]);
  }

  double outer_ratio = 0.0, inner_curve_s = 0.0, outer_curve_s = 0.0;
  {
    const geometry::Region r{geometry::rectangle(0.075, 0.05)};
    const auto support = geometry::discretize_support(r, 0.002);
    const geometry::Vec2 contact(0.0, 0.019), cop(0.0, 0.0);
    const std::vector<double> rho = online::uniform_rho(201);
    for (const auto& bc : {exact, mechanics::BoundClass{mechanics::ClassKind::Fraction, 0.25}}) {
      const auto set = mechanics::make_support_set(support, r, contact, cop, bc, {});
      const auto t0 = Clock::now();
      solve::NodeValues nodes;
      solve::FastSolver fast;
      for (double x : rho) {
        const auto b = fast.solve(set, x);
        nodes.omega_lo.push_back(b.omega_lo);
        nodes.omega_hi.push_back(b.omega_hi);
        nodes.status.push_back(b.status);
      }
      const auto cells = solve::certify_cells(set, rho, {}, &nodes);
      const auto t1 = Clock::now();
      // What tables with fit.dominate = outer compute (sweep::outer_task): outer
      // cells on the same grid, searches started from the point solves.
      const auto outer_set = mechanics::make_outer_set(r, 0.002, contact, cop, bc, {});
      std::vector<double> lo, hi;
      for (size_t c = 0; c + 1 < rho.size(); ++c) {
        lo.push_back(std::min(nodes.omega_lo[c], nodes.omega_lo[c + 1]));
        hi.push_back(std::max(nodes.omega_hi[c], nodes.omega_hi[c + 1]));
      }
      solve::OuterOptions oo;
      oo.tolerance = sweep::kTableOuterTolerance;
      const auto env = solve::outer_cells(outer_set, rho, lo, hi, oo);
      const auto t2 = Clock::now();
      if (!env.message.empty() || cells.cells.empty()) throw std::runtime_error("outer bench: " + env.message);
      inner_curve_s += std::chrono::duration<double>(t1 - t0).count();
      outer_curve_s += std::chrono::duration<double>(t2 - t1).count();
    }
    outer_ratio = outer_curve_s / inner_curve_s;
    std::printf("%-28s exact + fraction 0.25, 201 rho, 1 thread: inner %.2f s, outer %.2f s (%.1fx)\n",
                "outer cells (acrylic)", inner_curve_s, outer_curve_s, outer_ratio);
  }

  const config::Config cfg = config::load_config(mit);
  const auto models = model::build_models(cfg);
  // The MIT protocol on the config's own 201 rho (no check grid).
  config::Config protocol = cfg;
  protocol.fit.check_factor = 1;
  const auto t0 = Clock::now();
  const auto sweep = sweep::run_sweep(protocol, models, sweep::Shard{}, omp_get_max_threads(), {}, false);
  const double mit_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  long evals = 0, ends = 0;
  for (const auto& t : sweep.tasks) {
    evals += t.evaluations;
    for (BoundStatus s : t.status) ends += s == BoundStatus::Ok ? 2 : 0;
  }
  const double per_end = ends ? static_cast<double>(evals) / ends : 0.0;
  std::printf("%-28s %zu tasks x %zu rho on %d threads: %.2f s, %.2f LP evaluations per bound end\n",
              "MIT protocol sweep", sweep.tasks.size(), sweep.rho_dense.size(), omp_get_max_threads(), mit_seconds,
              per_end);
  // The table sweep: the config as `make tables` runs it (dense check grid,
  // certified cells).
  double certified_seconds = -1.0;
  if (!quick) {
    const auto tc = Clock::now();
    const auto full = sweep::run_sweep(cfg, models, sweep::Shard{}, omp_get_max_threads());
    certified_seconds = std::chrono::duration<double>(Clock::now() - tc).count();
    std::printf("%-28s %zu tasks x %zu rho + cells on %d threads: %.2f s\n", "MIT certified sweep",
                full.tasks.size(), full.rho_dense.size(), omp_get_max_threads(), certified_seconds);
  }
  std::printf(
      "{\"speedup_n600\": %.1f, \"speedup_n2500\": %.1f, \"speedup_fraction_n600\": %.1f, "
      "\"fraction_over_exact\": %.2f, \"growth_4n\": %.2f, \"mit_sweep_seconds\": %.2f, \"evals_per_bound\": %.2f, "
      "\"mit_certified_sweep_seconds\": %.2f, \"fourier_eval_ns\": %.1f, \"online_curve_ms_exact\": %.1f, "
      "\"online_curve_ms_fraction\": %.1f, \"outer_over_inner_sweep\": %.2f, \"inner_cells_seconds\": %.2f, "
      "\"outer_cells_seconds\": %.2f}\n",
      rows[0].ref / rows[0].fast, rows[1].ref / rows[1].fast, rows[2].ref / rows[2].fast, rows[2].fast / rows[0].fast,
      fast_4n / fast_n, mit_seconds, per_end, certified_seconds, ns_per_eval, online_ms[0], online_ms[1], outer_ratio,
      inner_curve_s, outer_curve_s);
  return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pullbounds-bench: error: %s\n", e.what());
    return 1;
  }
}
