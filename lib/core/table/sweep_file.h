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

// A task's certified cells (rho_cells, cell_upper, cell_lower, cell_kind,
// cell_status) under `node`: the same datasets in sweep files and tables.
void write_cells(const h5::Node& node, const sweep::TaskResult& r);
// The outer cells (schema 2.2), when r has them; nothing otherwise.
void write_outer_cells(const h5::Node& node, const sweep::TaskResult& r);

void write_sweep(const config::Config& config, const sweep::SweepResult& result, const std::string& path);
// Reads a sweep file; `config_sha256_out` receives the config hash it was made from.
sweep::SweepResult read_sweep(const std::string& path, std::string* config_sha256_out = nullptr);

}  // namespace pullbounds::table
