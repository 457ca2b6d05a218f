#include "table/sweep_file.h"

#include "io/atomic_output.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/h5io.h"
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

// The dataset names of one set of cells (the certified ones, or the outer
// ones), so that writing and reading are one code each.
struct CellNames {
  const char *rho, *upper, *lower, *kind, *status;
};
constexpr CellNames kCertified{schema::kRhoCells, schema::kCellUpper, schema::kCellLower, schema::kCellKind,
                               schema::kCellStatus};
constexpr CellNames kOuter{schema::kOuterRhoCells, schema::kOuterUpper, schema::kOuterLower, schema::kOuterKind,
                           schema::kOuterStatus};
void write_cell_set(const h5::Node& node, const CellNames& n, const std::vector<double>& rho,
                    const std::vector<double>& upper, const std::vector<double>& lower,
                    const std::vector<int32_t>& kind, const std::vector<int32_t>& status) {
  const hsize_t c = kind.size();
  h5::write_doubles(node, n.rho, rho, {c + 1});
  h5::write_doubles(node, n.upper, upper, {c, 2});
  h5::write_doubles(node, n.lower, lower, {c, 2});
  h5::write_ints(node, n.kind, kind, {c});
  h5::write_ints(node, n.status, status, {c});
}
void read_cell_set(const h5::Node& gn, const CellNames& n, std::vector<double>& rho, std::vector<double>& upper,
                   std::vector<double>& lower, std::vector<int32_t>& kind, std::vector<int32_t>& status) {
  rho = h5::read_doubles(gn, n.rho);
  upper = h5::read_doubles(gn, n.upper);
  lower = h5::read_doubles(gn, n.lower);
  kind = h5::read_ints(gn, n.kind);
  status = h5::read_ints(gn, n.status);
  const size_t c = rho.size() < 2 ? 0 : rho.size() - 1;
  if (c == 0 || kind.size() != c || status.size() != c || upper.size() != 2 * c || lower.size() != 2 * c)
    throw std::runtime_error(gn.where("") + ": cell datasets do not match " + n.rho + " in length");
}
}  // namespace

void write_cells(const h5::Node& node, const TaskResult& r) {
  write_cell_set(node, kCertified, r.cell_rho, r.cell_upper, r.cell_lower, r.cell_kind, r.cell_status);
}

void write_outer_cells(const h5::Node& node, const TaskResult& r) {
  if (!r.outer_rho.empty())
    write_cell_set(node, kOuter, r.outer_rho, r.outer_upper, r.outer_lower, r.outer_kind, r.outer_status);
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
    // The same content digest as a table's (docs/theory.md §11): read_sweep
    // refuses a file whose numbers were edited or damaged.
    h5::write_attr(root, schema::kAttrDigest, h5::content_digest(root));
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
    read_cell_set(gn, kCertified, tr.cell_rho, tr.cell_upper, tr.cell_lower, tr.cell_kind, tr.cell_status);
    tr.cell_evaluations = h5::read_attr_int(gn, schema::kAttrCellEvaluations);
    if (h5::exists(gn, schema::kOuterRhoCells)) {
      read_cell_set(gn, kOuter, tr.outer_rho, tr.outer_upper, tr.outer_lower, tr.outer_kind, tr.outer_status);
      tr.outer_evaluations = h5::read_attr_int(gn, schema::kAttrOuterEvaluations);
    }
  }
  return r;
}

}  // namespace pullbounds::table
