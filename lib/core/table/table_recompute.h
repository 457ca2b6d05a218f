#pragma once
// Re-deriving a table's numbers from what it embeds (docs/theory.md §11): a
// table is a cache of a deterministic computation from its geometry (outline,
// support points, contacts, CoPs, Peshkin disc) and config, so recomputing a
// random subset of its samples and cells refuses any numeric edit the
// geometry does not explain, which a content digest (anyone can recompute it)
// cannot.
//
// - Samples: the point solve (FastSolver, covering proof on) at the sample's
//   rho, compared with the stored omega_lo and omega_hi to the sweep's
//   tolerance, slack 4 tol + 1e-9 |omega| (the ends are the outer sides of
//   brackets of width tol, moved outwards by at most a few quarter tolerances
//   by the covering's steps), and the status must agree. A stored end further
//   out than recomputed is refused (an outward edit); one further in is
//   checked by proof: the covering from the stored value (omega_cover.h) must
//   not move past the slack (a recomputation can land on a looser valid end:
//   that alone is no evidence against the table).
// - Cells: a recomputed cell would depend on its neighbours (the node
//   relaxations' widths, the refinement), so cells are checked for what they
//   claim: the point solves at both ends and at random rho inside lie within
//   the cell's interval (to the same slack), or, where a point solve does
//   not, the covering from the cell's bound at that rho does not move. An
//   edit that tightens a cell past the truth is refused; one that only
//   loosens it is safe and passes.
// - Empty classes (feasible = 0): one solve must find the class empty.
// Deterministic for a seed; parallel over items, each with its own solver.

#include "pullbounds/table.h"

#include <cstdint>
#include <string>
#include <vector>

namespace pullbounds::table {

struct RecomputeOptions {
  long samples = 1000;  // samples to recompute; -1: all
  long cells = 1000;    // cells (per side) to check; -1: all
  int probes_per_cell = 2;  // random interior rho per cell, besides its two ends
  uint64_t seed = 20261224;
  double tolerance = 1e-10;  // rad/m: the sweep's (config solver.tolerance)
  int threads = 0;           // 0: all cores
};

struct RecomputeReport {
  long samples = 0, cells = 0, point_solves = 0, empty_classes = 0;
  long mismatches = 0;
  double worst_sample_delta = 0.0;  // rad/m
  double worst_cell_excess = 0.0;   // rad/m beyond a cell (<= slack when consistent)
  std::vector<std::string> problems;  // the first few, one line each
  double seconds = 0.0;
};

// `path` is the table's file (for the Peshkin disc attributes the runtime
// does not keep). Throws std::runtime_error when the table cannot be read.
RecomputeReport recompute_table(const Table& table, const std::string& path, const RecomputeOptions& options);

// The solver tolerance a table's embedded config asks for (solver.tolerance,
// default 1e-10 rad/m).
double table_solver_tolerance(const Table& table);

}  // namespace pullbounds::table
