#pragma once
// The sweep stage: every (object, contact, class) of a config over the dense
// rho grid (the config's samples with check_factor - 1 points inserted in
// each interval, so the samples are every check_factor-th dense point).
//
// Each task also certifies every interval of the dense grid (cells/cell_solver.h)
// from its point solves. Where the grid is symmetric under the half turn
// (rho -> rho + pi, half_turn.h) and the config's solver.half_turn is on
// (the default), only rho in [-pi, 0] are solved and certified and the
// rest mirrored, which halves the work.
//
// Tasks are numbered object-major, then contact, then class; task t belongs
// to shard k of n when t % n == k. Each task runs on one thread with its own
// FastSolver, reset at the task's start, and writes only its own slot, so the
// result is bit-identical at any thread count and any sharding.

#include "config/config.h"
#include "pullbounds/cell_set.h"
#include "outer/outer_cells.h"
#include "model/object_model.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pullbounds::sweep {

struct Shard {
  int index = 0;  // k, 0-based
  int count = 1;  // n
  std::string to_string() const { return std::to_string(index) + "/" + std::to_string(count); }
};
Shard parse_shard(const std::string& text);  // "k/n"; throws std::invalid_argument

struct TaskResult {
  bool done = false;                 // false: belongs to another shard
  int n_points = 0;                  // support points of the class
  double mass_cap = 0.0;             // U (inf = none)
  std::vector<double> omega_lo, omega_hi;  // on the dense grid, rad/m (0 where not ok)
  std::vector<BoundStatus> status;   // per dense rho
  // The last mirrored_rho dense rho were not solved but mirrored by the half
  // turn (half_turn.h), and so were their cells (config solver.half_turn).
  // Not stored in sweep files (0 when read back).
  long mirrored_rho = 0;
  long evaluations = 0;
  // The covering proofs (solve/omega_cover.h) of the point solves and of the
  // cells' node roots: LP solves, and solves / node roots whose covering hit
  // its work limit (their ends are the bracket's: valid, loose).
  long cover_lps = 0, unproven = 0;
  long cell_cover_lps = 0, cell_unproven = 0;
  // Certified cells (docs/theory.md §9, cells/certify_grid.h) on the dense
  // grid refined next to rho = 0 and +-pi.
  CellSet cells;
  long cell_evaluations = 0;
  // Outer cells of the continuous object (docs/theory.md §10; outer/outer_envelope.h:
  // outer_cells) on the sample grid refined next to the zeros of sin, when
  // the config's fit.dominate is outer (else empty).
  CellSet outer;
  long outer_evaluations = 0;
};

struct SweepResult {
  std::vector<double> rho_dense;     // radians
  int check_factor = 1;
  Shard shard;
  std::string git_commit;            // read from a sweep file: the build that wrote it
  std::vector<TaskResult> tasks;     // size objects x contacts x classes
};

// Fills r's outer fields (thread-safe): outer cells on the sample grid
// `samples` (every factor-th dense node), searches started from the dense
// point solves inside each cell.
// Root tolerance of the outer cells, rad/m: a cell's bound is at most this
// above its relaxation's root, twenty times below the shipped configs' fit
// tolerance (0.02 rad/m; acrylic bench: the outer gaps grow 0.05-0.08% from
// 1e-4, with a fifth fewer evaluations).
inline constexpr double kTableOuterTolerance = 1e-3;
void outer_task(const mechanics::OuterSet& set, const std::vector<double>& samples, const std::vector<double>& rho_dense,
                int factor, TaskResult& r);

std::vector<double> dense_grid(const std::vector<double>& samples, int factor);

struct TaskIndex {
  size_t object, contact, bound_class;
};
std::vector<TaskIndex> enumerate_tasks(const config::Config& config);

// Called from one thread at a time with (tasks done, tasks in this shard).
using Progress = std::function<void(size_t done, size_t total)>;

// certify = false skips the certified cells (benchmarks of the point solves
// only; such a result cannot become a table). An exception in any task is
// rethrown here (the first in task order) after every task has stopped.
SweepResult run_sweep(const config::Config& config, const std::vector<model::ObjectModel>& models,
                      const Shard& shard, int threads, const Progress& progress = {}, bool certify = true);

// Checks that `shards` (as read from the files `names`) are exactly the
// shards 0..n-1 of one n-way run: throws std::invalid_argument with one line
// naming the file for a shard of another shard count ("FILE is shard 1/4, but
// FILE0 is shard 0/8"), a shard given twice ("FILE: shard 2/8 again, also in
// FILE2") or a missing one ("shard 3/8 is missing (have 7 of 8 files)").
void check_shard_set(const std::vector<Shard>& shards, const std::vector<std::string>& names);
// Joins shard results into the result a single run produces; throws
// std::invalid_argument if shards overlap, are missing, or disagree on the grid.
SweepResult merge(const std::vector<SweepResult>& shards);

}  // namespace pullbounds::sweep
