#include "table/sweep_file.h"

#include "io/atomic_output.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/cell_set_io.h"
#include "pullbounds_internal/h5io.h"
#include "pullbounds_internal/sha256.h"
#include "pullbounds_internal/table_digest.h"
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
      h5::write_statuses(gn, schema::kStatus, r.status);
      h5::write_attr(gn, schema::kAttrNPoints, int64_t{r.n_points});
      h5::write_attr(gn, schema::kAttrMassCap, r.mass_cap);
      h5::write_attr(gn, schema::kAttrEvaluations, int64_t{r.evaluations});
      h5::write_cell_set(gn, h5::kInnerCellNames, r.cells);
      h5::write_attr(gn, schema::kAttrCellEvaluations, int64_t{r.cell_evaluations});
      if (!r.outer.empty()) {
        h5::write_cell_set(gn, h5::kOuterCellNames, r.outer);
        h5::write_attr(gn, schema::kAttrOuterEvaluations, int64_t{r.outer_evaluations});
      }
    }
    // The same content digest as a table's (docs/theory.md §11): read_sweep
    // refuses a file whose numbers were edited or damaged.
    h5::write_attr(root, schema::kAttrDigest, h5::content_digest(root));
    file.close();
  }
  out.commit();
}

SweepResult read_sweep(const std::string& path, const config::Config& config) {
  h5::File file = h5::File::open_read(path);
  const h5::Node root = file.root();
  if (h5::read_attr_string(root, schema::kAttrFormat) != schema::kFormatSweep)
    throw std::runtime_error(path + ": not a sweep file (format attribute is not '" +
                             std::string(schema::kFormatSweep) + "')");
  // Integrity first: the digest over every dataset and numeric attribute.
  if (!h5::has_attr(root, schema::kAttrDigest))
    throw std::runtime_error(path + ": no content digest (" + std::string(schema::kAttrDigest) +
                             "): written by an older pullbounds-sweep or altered; rerun the sweep");
  if (h5::read_attr_string(root, schema::kAttrDigest) != h5::content_digest(root))
    throw std::runtime_error(path + ": content digest mismatch: the sweep file was altered or damaged; rerun the sweep");
  SweepResult r;
  r.git_commit = h5::read_attr_string(root, schema::kAttrGitCommit);
  r.shard = parse_shard(h5::read_attr_string(root, schema::kAttrShard));
  r.check_factor = static_cast<int>(h5::read_attr_int(root, schema::kAttrCheckFactor));
  r.rho_dense = h5::read_doubles(root, schema::kRhoDense);
  r.tasks.resize(static_cast<size_t>(h5::read_attr_int(root, schema::kAttrTaskCount)));
  if (h5::read_attr_string(root, schema::kAttrConfigSha256) != io::sha256_hex(config.text))
    throw std::runtime_error(path + ": config_sha256 differs from " + config.path +
                             " (made from another config: rerun the sweep)");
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
    tr.status = h5::read_statuses(gn, schema::kStatus);
    if (tr.omega_lo.size() != r.rho_dense.size() || tr.omega_hi.size() != r.rho_dense.size() ||
        tr.status.size() != r.rho_dense.size())
      throw std::runtime_error(gn.where("") + ": datasets do not match rho_dense in length");
    tr.n_points = static_cast<int>(h5::read_attr_int(gn, schema::kAttrNPoints));
    tr.mass_cap = h5::read_attr_double(gn, schema::kAttrMassCap);
    tr.evaluations = h5::read_attr_int(gn, schema::kAttrEvaluations);
    tr.cells = h5::read_cell_set(gn, h5::kInnerCellNames);
    tr.cell_evaluations = h5::read_attr_int(gn, schema::kAttrCellEvaluations);
    if (h5::exists(gn, schema::kOuterRhoCells)) {
      tr.outer = h5::read_cell_set(gn, h5::kOuterCellNames);
      tr.outer_evaluations = h5::read_attr_int(gn, schema::kAttrOuterEvaluations);
    }
  }
  return r;
}

}  // namespace pullbounds::table
