#include "fit/sweep_fits.h"

#include "cells/cell_union.h"
#include "parallel/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <ostream>
#include <stdexcept>

namespace pullbounds::fit {
namespace {

// A class is empty at every rho or at none (its CoP feasibility lives in the
// body frame): anything but all solved or all empty is a failure, and a table
// must not mark a failed class empty. Empty: feasible; else why not.
std::string feasibility(const sweep::TaskResult& r, bool& feasible) {
  const auto ok = [](BoundStatus s) { return s == BoundStatus::Ok; };
  const bool points = std::all_of(r.status.begin(), r.status.end(), ok);
  feasible = points && r.cells.all_certified();
  if (points && !feasible) return "a certified cell failed although every point solve succeeded";
  const auto empty = [](BoundStatus s) { return s == BoundStatus::InfeasibleClass; };
  if (!feasible && !std::all_of(r.status.begin(), r.status.end(), empty))
    return "point solves failed (numerically) at some rho: the class is not empty, and it has no proven bounds";
  return {};
}

// The task's fits, or why it has none although its class is not empty.
std::string fit_task(const config::Config& config, const sweep::SweepResult& sweep, const sweep::TaskResult& r,
                     TaskFit& f) {
  const std::string why = feasibility(r, f.feasible);
  const size_t step = static_cast<size_t>(sweep.check_factor);
  for (size_t j = 0; j < r.omega_lo.size(); j += step) {
    f.lo.push_back(r.omega_lo[j]);
    f.hi.push_back(r.omega_hi[j]);
    f.status.push_back(r.status[j]);
  }
  if (!why.empty() || !f.feasible) return why;
  CellSet both;
  const bool outer = config.fit.dominate == Dominates::Outer;
  if (outer) {
    if (r.outer.empty()) return "fit.dominate is outer but the sweep has no outer cells (re-run pullbounds-sweep)";
    for (BoundStatus s : r.outer.status)
      if (s == BoundStatus::Failed) return "an outer cell failed: the fits cannot be proven for the continuous object";
    both = unite_cells(r.cells, r.outer);
  }
  const CellSet& cells = outer ? both : r.cells;
  f.upper = fit_curve(config.rho, f.hi, sweep.rho_dense, r.omega_hi, Side::Upper, config.fit, &cells);
  f.lower = fit_curve(config.rho, f.lo, sweep.rho_dense, r.omega_lo, Side::Lower, config.fit, &cells);
  return {};
}

}  // namespace

std::string FitSummary::BriefReport() const {
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "%d curves (%d in empty classes skipped), K <= %d, worst fit error on the check grid %.3g rad/m, "
                "%d over fit.tolerance",
                curves, infeasible_curves, max_order_used, worst_error_check, over_tolerance);
  return buf;
}

std::ostream& operator<<(std::ostream& os, const FitSummary& s) { return os << s.BriefReport(); }

SweepFits fit_sweep(const config::Config& config, const sweep::SweepResult& sweep, int threads,
                    const sweep::Progress& progress) {
  const auto tasks = sweep::enumerate_tasks(config);
  if (sweep.tasks.size() != tasks.size() || sweep.check_factor != config.fit.check_factor ||
      sweep.rho_dense != sweep::dense_grid(config.rho, config.fit.check_factor))
    throw std::runtime_error("the sweep does not belong to config " + config.path + " (task list or rho grid differ)");
  for (size_t t = 0; t < tasks.size(); ++t)
    if (!sweep.tasks[t].done)
      throw std::runtime_error("sweep is partial (task " + std::to_string(t) + " missing): merge the shards first");
  SweepFits out;
  out.tasks.resize(tasks.size());
  std::vector<std::string> why(tasks.size());
  std::atomic<size_t> fitted{0};
  parallel::for_each_index(static_cast<long>(tasks.size()), threads, [&](long i) {
    const size_t t = static_cast<size_t>(i);
    why[t] = fit_task(config, sweep, sweep.tasks[t], out.tasks[t]);
    const size_t d = ++fitted;
    if (progress) {
#pragma omp critical(pullbounds_progress)
      progress(d, tasks.size());
    }
  });
  FitSummary& summary = out.summary;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const auto& ti = tasks[t];
    const std::string where = config.objects[ti.object].name + " contact " + std::to_string(ti.contact) + " " +
                              config.classes[ti.bound_class].key();
    const TaskFit& f = out.tasks[t];
    if (!why[t].empty()) throw std::runtime_error(where + ": " + why[t]);
    if (!f.feasible) {
      summary.infeasible_curves += 2;
      continue;
    }
    for (const CurveFit* c : {&f.upper, &f.lower}) {
      const char* bound = c == &f.upper ? "upper" : "lower";
      if (c->status == FitStatus::Failed)
        throw std::runtime_error("fit failed for " + where + " " + bound + ": " + c->message);
      // The fitter's own definition of safe, not a second threshold here.
      if (c->status == FitStatus::Unproven)
        throw std::runtime_error("conservative fit for " + where + " " + bound + " is not proven safe (check grid " +
                                 std::to_string(c->max_violation_check) + " rad/m, cells " +
                                 (c->dominates_cells ? "dominated" : "not dominated") + ")");
      ++summary.curves;
      summary.over_tolerance += c->within_tolerance ? 0 : 1;
      summary.worst_error_check = std::max(summary.worst_error_check, c->max_error_check);
      summary.max_order_used = std::max(summary.max_order_used, c->series.order());
    }
  }
  return out;
}

}  // namespace pullbounds::fit
