#include "table/table_writer.h"

#include "cells/cell_union.h"
#include "fit/fourier_fit.h"
#include "io/atomic_output.h"
#include "parallel/parallel_for.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/table_digest.h"
#include "table/sweep_file.h"
#include "solve/bound_result.h"
#include "table/geometry_writer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pullbounds::table {
using pullbounds::CellTable;
namespace {


struct TaskFits {
  bool feasible = false;
  std::string message;  // why a task with point solves has no fits
  std::vector<double> lo, hi;  // samples
  std::vector<int32_t> status;
  fit::CurveFit upper, lower;
};

void write_fit(const h5::Node& parent, const char* name, const fit::CurveFit& f, const config::FitOptions& o) {
  h5::Handle g = h5::create_group(parent, name);
  const h5::Node gn{g.id(), parent.file, parent.path + "/" + name};
  h5::write_doubles(gn, schema::kCoeffA, f.series.a, {f.series.a.size()});
  h5::write_doubles(gn, schema::kCoeffB, f.series.b, {f.series.b.size()});
  h5::write_attr(gn, schema::kAttrOrder, int64_t{f.series.order()});
  h5::write_attr(gn, schema::kAttrKinkZero, f.series.kink_zero);
  h5::write_attr(gn, schema::kAttrKinkPi, f.series.kink_pi);
  h5::write_attr(gn, schema::kAttrFitMethod, std::string(config::to_string(o.method)));
  h5::write_attr(gn, schema::kAttrErrorSamples, f.max_error_samples);
  h5::write_attr(gn, schema::kAttrErrorCheck, f.max_error_check);
  h5::write_attr(gn, schema::kAttrViolationCheck, f.max_violation_check);
  h5::write_attr(gn, schema::kAttrCheckPoints, int64_t{f.check_points});
  h5::write_attr(gn, schema::kAttrWithinTolerance, int64_t{f.within_tolerance ? 1 : 0});
  h5::write_attr(gn, schema::kAttrFitTolerance, o.tolerance);
  h5::write_attr(gn, schema::kAttrEquilibriumWeight, o.equilibrium_weight);
  h5::write_attr(gn, schema::kAttrValueAtZero, f.series.value(0.0));
  h5::write_attr(gn, schema::kAttrCellMargin, f.min_cell_margin);
}

}  // namespace

TableSummary write_table(const config::Config& config, const std::vector<model::ObjectModel>& models,
                         const sweep::SweepResult& sweep, const std::string& path, int threads,
                         const sweep::Progress& progress) {
  const auto tasks = sweep::enumerate_tasks(config);
  if (sweep.tasks.size() != tasks.size() || sweep.rho_dense != sweep::dense_grid(config.rho, config.fit.check_factor))
    throw std::runtime_error(path + ": the sweep does not belong to config " + config.path +
                             " (task list or rho grid differ)");
  for (size_t t = 0; t < tasks.size(); ++t)
    if (!sweep.tasks[t].done) throw std::runtime_error("sweep is partial (task " + std::to_string(t) + " missing): merge the shards first");
  const int factor = sweep.check_factor;
  std::vector<TaskFits> fits(tasks.size());
  const long n = static_cast<long>(tasks.size());
  std::atomic<size_t> fitted{0};
  const auto report = [&] {
    const size_t d = ++fitted;
    if (progress) {
#pragma omp critical(pullbounds_progress)
      progress(d, tasks.size());
    }
  };
  parallel::for_each_index(n, threads, [&](long t) {
    const sweep::TaskResult& r = sweep.tasks[static_cast<size_t>(t)];
    TaskFits& f = fits[static_cast<size_t>(t)];
    const auto ok = [](int32_t s) { return s == static_cast<int32_t>(solve::BoundStatus::Ok); };
    f.feasible = std::all_of(r.status.begin(), r.status.end(), ok) &&
                 std::all_of(r.cell_status.begin(), r.cell_status.end(), ok);
    if (std::all_of(r.status.begin(), r.status.end(), ok) && !f.feasible)
      f.message = "a certified cell failed although every point solve succeeded";
    // A class is empty at every rho or at none (its CoP feasibility lives in
    // the body frame): anything but all solved or all empty is a failure, and
    // a table must not mark a failed class empty.
    const auto empty = [](int32_t s) { return s == static_cast<int32_t>(solve::BoundStatus::InfeasibleClass); };
    if (!f.feasible && f.message.empty() && !std::all_of(r.status.begin(), r.status.end(), empty))
      f.message = "point solves failed (numerically) at some rho: the class is not empty, and it has no proven bounds";
    for (size_t j = 0; j < r.omega_lo.size(); j += static_cast<size_t>(factor)) {
      f.lo.push_back(r.omega_lo[j]);
      f.hi.push_back(r.omega_hi[j]);
      f.status.push_back(r.status[j]);
    }
    if (!f.feasible) return report();
    // fit.dominate = outer: the union of the inner and the outer cells (cells/cell_union.h).
    fit::CellUnion both;
    const bool outer = config.fit.dominate == fit::Dominate::Outer;
    if (outer) {
      if (r.outer_rho.empty()) {
        f.message = "fit.dominate is outer but the sweep has no outer cells (re-run pullbounds-sweep)";
        return report();
      }
      for (int32_t s : r.outer_status)
        if (s == static_cast<int32_t>(solve::BoundStatus::Failed)) {
          f.message = "an outer cell failed: the fits cannot be proven for the continuous object";
          return report();
        }
      both = fit::unite_cells({&r.cell_rho, &r.cell_upper, &r.cell_lower, &r.cell_status},
                              {&r.outer_rho, &r.outer_upper, &r.outer_lower, &r.outer_status});
    }
    const CellTable up = outer ? CellTable{&both.rho, &both.upper, &both.status}
                               : CellTable{&r.cell_rho, &r.cell_upper, &r.cell_status};
    const CellTable low = outer ? CellTable{&both.rho, &both.lower, &both.status}
                                : CellTable{&r.cell_rho, &r.cell_lower, &r.cell_status};
    f.upper = fit::fit_curve(config.rho, f.hi, sweep.rho_dense, r.omega_hi, fit::Side::Upper, config.fit, &up);
    f.lower = fit::fit_curve(config.rho, f.lo, sweep.rho_dense, r.omega_lo, fit::Side::Lower, config.fit, &low);
    report();
  });

  TableSummary summary;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const auto& ti = tasks[t];
    const std::string where = config.objects[ti.object].name + " contact " + std::to_string(ti.contact) + " " +
                              config.classes[ti.bound_class].key();
    if (!fits[t].message.empty()) throw std::runtime_error(where + ": " + fits[t].message);
    if (!fits[t].feasible) {
      summary.infeasible_curves += 2;
      continue;
    }
    for (const auto* f : {&fits[t].upper, &fits[t].lower}) {
      const char* bound = f == &fits[t].upper ? schema::kUpper : schema::kLower;
      if (f->status == fit::FitStatus::Failed)
        throw std::runtime_error("fit failed for " + where + " " + bound + ": " + f->message);
      // The fitter's own definition of safe, not a second threshold here.
      if (f->status == fit::FitStatus::Unproven)
        throw std::runtime_error("conservative fit for " + where + " " + bound + " is not proven safe (check grid " +
                                 std::to_string(f->max_violation_check) + " rad/m, cells " +
                                 (f->dominates_cells ? "dominated" : "not dominated") + ")");
      ++summary.curves;
      summary.over_tolerance += f->within_tolerance ? 0 : 1;
      summary.worst_error_check = std::max(summary.worst_error_check, f->max_error_check);
      summary.max_order_used = std::max(summary.max_order_used, f->series.order());
    }
  }

  io::AtomicOutput out(path);
  {
    h5::File file = h5::File::create(out.temporary_path());
    const h5::Node root = file.root();
    write_provenance(root, config, schema::kFormatTable);
    h5::Handle objects = h5::create_group(root, schema::kObjects);
    const h5::Node on{objects.id(), path, std::string("/") + schema::kObjects};
    size_t t = 0;
    for (size_t o = 0; o < config.objects.size(); ++o) {
      const auto& spec = config.objects[o];
      h5::Handle og = h5::create_group(on, spec.name);
      const h5::Node obn{og.id(), path, on.path + "/" + spec.name};
      write_object_geometry(obn, models[o]);
      for (size_t k = 0; k < spec.contacts.size(); ++k) {
        const std::string cname = schema::contact_group(k);
        h5::Handle cg = h5::create_group(obn, cname);
        const h5::Node cn{cg.id(), path, obn.path + "/" + cname};
        h5::write_doubles(cn, schema::kContact, {spec.contacts[k].x(), spec.contacts[k].y()}, {2});
        h5::write_doubles(cn, schema::kCop, {spec.cops[k].x(), spec.cops[k].y()}, {2});
        h5::write_doubles(cn, schema::kRho, config.rho, {config.rho.size()});
        for (size_t c = 0; c < config.classes.size(); ++c, ++t) {
          const TaskFits& f = fits[t];
          h5::Handle kg = h5::create_group(cn, config.classes[c].key());
          const h5::Node kn{kg.id(), path, cn.path + "/" + config.classes[c].key()};
          h5::write_doubles(kn, schema::kOmegaLo, f.lo, {f.lo.size()});
          h5::write_doubles(kn, schema::kOmegaHi, f.hi, {f.hi.size()});
          h5::write_ints(kn, schema::kStatus, f.status, {f.status.size()});
          h5::write_attr(kn, schema::kAttrFeasible, int64_t{f.feasible ? 1 : 0});
          write_cells(kn, sweep.tasks[t]);
          h5::write_attr(kn, schema::kAttrDominates,
                         std::string(config.fit.dominate == fit::Dominate::Outer ? schema::kDominatesOuter
                                                                                  : schema::kDominatesInner));
          if (config.fit.dominate == fit::Dominate::Outer) write_outer_cells(kn, sweep.tasks[t]);
          h5::write_attr(kn, schema::kAttrNPoints, int64_t{sweep.tasks[t].n_points});
          h5::write_attr(kn, schema::kAttrMassCap,  // 0 = no cap (exact, peshkin)
                         std::isfinite(sweep.tasks[t].mass_cap) ? sweep.tasks[t].mass_cap : 0.0);
          if (f.feasible) {
            write_fit(kn, schema::kUpper, f.upper, config.fit);
            write_fit(kn, schema::kLower, f.lower, config.fit);
          }
        }
      }
    }
    // The content digest over everything written (docs/theory.md §11): every
    // loader recomputes and compares it. Computed on the file in memory,
    // before close() writes its image.
    h5::write_attr(root, schema::kAttrDigest, h5::content_digest(root));
    file.close();
  }
  out.commit();
  return summary;
}

}  // namespace pullbounds::table
