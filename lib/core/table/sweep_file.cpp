#include "table/sweep_file.h"

#include "io/atomic_output.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/h5io.h"
#include "table/geometry_writer.h"

#include <cstdio>
#include <limits>
#include <stdexcept>

namespace pullbounds::table {
using sweep::SweepResult;
using sweep::TaskResult;
using sweep::parse_shard;
namespace {
std::string task_name(size_t t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%05zu", schema::kTaskPrefix, t);
  return buf;
}
}  // namespace

void write_cells(const h5::Node& node, const TaskResult& r) {
  const hsize_t c = r.cell_kind.size();
  h5::write_doubles(node, schema::kRhoCells, r.cell_rho, {c + 1});
  h5::write_doubles(node, schema::kCellUpper, r.cell_upper, {c, 2});
  h5::write_doubles(node, schema::kCellLower, r.cell_lower, {c, 2});
  h5::write_ints(node, schema::kCellKind, r.cell_kind, {c});
  h5::write_ints(node, schema::kCellStatus, r.cell_status, {c});
}

void write_outer_cells(const h5::Node& node, const TaskResult& r) {
  if (r.outer_rho.empty()) return;
  const hsize_t c = r.outer_kind.size();
  h5::write_doubles(node, schema::kOuterRhoCells, r.outer_rho, {c + 1});
  h5::write_doubles(node, schema::kOuterUpper, r.outer_upper, {c, 2});
  h5::write_doubles(node, schema::kOuterLower, r.outer_lower, {c, 2});
  h5::write_ints(node, schema::kOuterKind, r.outer_kind, {c});
  h5::write_ints(node, schema::kOuterStatus, r.outer_status, {c});
}

void write_sweep(const config::Config& config, const SweepResult& result, const std::string& path) {
  io::AtomicOutput out(path);
  {
    h5::File file = h5::File::create(out.temporary_path());
    const h5::Node root = file.root();
    table::write_provenance(root, config, schema::kFormatSweep);
    h5::write_attr(root, schema::kAttrShard, result.shard.to_string());
    h5::write_attr(root, schema::kAttrCheckFactor, int64_t{result.check_factor});
    h5::write_attr(root, schema::kAttrTaskCount, static_cast<int64_t>(result.tasks.size()));
    h5::write_doubles(root, schema::kRhoDense, result.rho_dense, {result.rho_dense.size()});
    h5::Handle tasks = h5::create_group(root, schema::kTasks);
    const h5::Node tn{tasks.id(), path, std::string("/") + schema::kTasks};
    for (size_t t = 0; t < result.tasks.size(); ++t) {
      const TaskResult& r = result.tasks[t];
      if (!r.done) continue;
      h5::Handle g = h5::create_group(tn, task_name(t));
      const h5::Node gn{g.id(), path, "/tasks/" + task_name(t)};
      const hsize_t n = r.omega_lo.size();
      h5::write_doubles(gn, schema::kOmegaLo, r.omega_lo, {n});
      h5::write_doubles(gn, schema::kOmegaHi, r.omega_hi, {n});
      h5::write_ints(gn, schema::kStatus, r.status, {n});
      h5::write_attr(gn, schema::kAttrNPoints, int64_t{r.n_points});
      h5::write_attr(gn, schema::kAttrMassCap, r.mass_cap);
      h5::write_attr(gn, schema::kAttrEvaluations, int64_t{r.evaluations});
      write_cells(gn, r);
      h5::write_attr(gn, schema::kAttrCellEvaluations, int64_t{r.cell_evaluations});
      write_outer_cells(gn, r);
      if (!r.outer_rho.empty()) h5::write_attr(gn, schema::kAttrOuterEvaluations, int64_t{r.outer_evaluations});
    }
    file.close();
  }
  out.commit();
}

SweepResult read_sweep(const std::string& path, std::string* config_sha256_out) {
  h5::File file = h5::File::open_read(path);
  const h5::Node root = file.root();
  if (h5::read_attr_string(root, schema::kAttrFormat) != schema::kFormatSweep)
    throw std::runtime_error(path + ": not a sweep file (format attribute is not '" +
                             std::string(schema::kFormatSweep) + "')");
  SweepResult r;
  r.shard = parse_shard(h5::read_attr_string(root, schema::kAttrShard));
  r.check_factor = static_cast<int>(h5::read_attr_int(root, schema::kAttrCheckFactor));
  r.rho_dense = h5::read_doubles(root, schema::kRhoDense);
  r.tasks.resize(static_cast<size_t>(h5::read_attr_int(root, schema::kAttrTaskCount)));
  if (config_sha256_out) *config_sha256_out = h5::read_attr_string(root, schema::kAttrConfigSha256);
  h5::Handle tasks = h5::open_group(root, schema::kTasks);
  const h5::Node tn{tasks.id(), path, std::string("/") + schema::kTasks};
  for (size_t t = 0; t < r.tasks.size(); ++t) {
    if (!h5::exists(tn, task_name(t))) continue;
    h5::Handle g = h5::open_group(tn, task_name(t));
    const h5::Node gn{g.id(), path, "/tasks/" + task_name(t)};
    TaskResult& tr = r.tasks[t];
    tr.done = true;
    tr.omega_lo = h5::read_doubles(gn, schema::kOmegaLo);
    tr.omega_hi = h5::read_doubles(gn, schema::kOmegaHi);
    tr.status = h5::read_ints(gn, schema::kStatus);
    if (tr.omega_lo.size() != r.rho_dense.size() || tr.omega_hi.size() != r.rho_dense.size() ||
        tr.status.size() != r.rho_dense.size())
      throw std::runtime_error(gn.where("") + ": datasets do not match rho_dense in length");
    tr.n_points = static_cast<int>(h5::read_attr_int(gn, schema::kAttrNPoints));
    tr.mass_cap = h5::read_attr_double(gn, schema::kAttrMassCap);
    tr.evaluations = h5::read_attr_int(gn, schema::kAttrEvaluations);
    tr.cell_rho = h5::read_doubles(gn, schema::kRhoCells);
    tr.cell_upper = h5::read_doubles(gn, schema::kCellUpper);
    tr.cell_lower = h5::read_doubles(gn, schema::kCellLower);
    tr.cell_kind = h5::read_ints(gn, schema::kCellKind);
    tr.cell_status = h5::read_ints(gn, schema::kCellStatus);
    const size_t cells = tr.cell_rho.size() - 1;
    if (tr.cell_kind.size() != cells || tr.cell_status.size() != cells || tr.cell_upper.size() != 2 * cells ||
        tr.cell_lower.size() != 2 * cells)
      throw std::runtime_error(gn.where("") + ": cell datasets do not match rho_cells in length");
    tr.cell_evaluations = h5::read_attr_int(gn, schema::kAttrCellEvaluations);
    if (h5::exists(gn, schema::kOuterRhoCells)) {
      tr.outer_rho = h5::read_doubles(gn, schema::kOuterRhoCells);
      tr.outer_upper = h5::read_doubles(gn, schema::kOuterUpper);
      tr.outer_lower = h5::read_doubles(gn, schema::kOuterLower);
      tr.outer_kind = h5::read_ints(gn, schema::kOuterKind);
      tr.outer_status = h5::read_ints(gn, schema::kOuterStatus);
      const size_t oc = tr.outer_rho.size() < 2 ? 0 : tr.outer_rho.size() - 1;
      if (oc == 0 || tr.outer_kind.size() != oc || tr.outer_status.size() != oc || tr.outer_upper.size() != 2 * oc ||
          tr.outer_lower.size() != 2 * oc)
        throw std::runtime_error(gn.where("") + ": outer cell datasets do not match outer_rho_cells in length");
      tr.outer_evaluations = h5::read_attr_int(gn, schema::kAttrOuterEvaluations);
    }
  }
  return r;
}

}  // namespace pullbounds::table
