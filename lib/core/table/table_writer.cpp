#include "table/table_writer.h"

#include "io/atomic_output.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/cell_set_io.h"
#include "pullbounds_internal/table_digest.h"
#include "solve/bound_result.h"
#include "table/geometry_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pullbounds::table {
namespace {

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

void write_table(const config::Config& config, const std::vector<model::ObjectModel>& models,
                 const sweep::SweepResult& sweep, const fit::SweepFits& fits, const std::string& path) {
  if (fits.tasks.size() != sweep.tasks.size() || sweep.tasks.size() != sweep::enumerate_tasks(config).size())
    throw std::invalid_argument(path + ": the fits, the sweep and the config differ in their task count");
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
          const fit::TaskFit& f = fits.tasks[t];
          h5::Handle kg = h5::create_group(cn, config.classes[c].key());
          const h5::Node kn{kg.id(), path, cn.path + "/" + config.classes[c].key()};
          h5::write_doubles(kn, schema::kOmegaLo, f.lo, {f.lo.size()});
          h5::write_doubles(kn, schema::kOmegaHi, f.hi, {f.hi.size()});
          h5::write_statuses(kn, schema::kStatus, f.status);
          h5::write_attr(kn, schema::kAttrFeasible, int64_t{f.feasible ? 1 : 0});
          h5::write_cell_set(kn, h5::kInnerCellNames, sweep.tasks[t].cells);
          h5::write_attr(kn, schema::kAttrDominates, std::string(to_string(config.fit.dominate)));
          if (config.fit.dominate == fit::Dominates::Outer && !sweep.tasks[t].outer.empty())
            h5::write_cell_set(kn, h5::kOuterCellNames, sweep.tasks[t].outer);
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
}

}  // namespace pullbounds::table
