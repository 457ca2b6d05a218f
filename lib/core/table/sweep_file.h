#pragma once
// HDF5 form of a (partial) sweep, format "pullbounds-sweep" (tables/SCHEMA.md):
// provenance, /rho_dense, @check_factor, @shard, and /tasks/task_NNNNN with
// omega_lo, omega_hi, status (dense grid) for every task the shard ran.
// Written atomically; the same SweepResult always gives the same bytes.

#include "config/config.h"
#include "pullbounds_internal/h5io.h"
#include "sweep/sweep.h"

#include <string>

namespace pullbounds::table {

// Cells are written and read by the one codec of tables and sweep files
// (pullbounds_internal/cell_set_io.h): the same datasets in both.
void write_sweep(const config::Config& config, const sweep::SweepResult& result, const std::string& path);
// Reads a sweep file made from `config` (its digest, then its config_sha256
// against the config's text: a file of another config throws
// std::runtime_error "PATH: config_sha256 differs from CONFIG (made from
// another config: rerun the sweep)"); every dataset checked on the way in
// (the cell codec's rules, lengths against rho_dense).
sweep::SweepResult read_sweep(const std::string& path, const config::Config& config);

}  // namespace pullbounds::table
