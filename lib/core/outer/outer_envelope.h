#pragma once
// The outer envelope of a bound curve over a rho grid: per cell J_c =
// [rho_c, rho_c+1] the interval [lower_c, upper_c] that contains the
// continuous object's feasible set at every rho of J_c (OuterSolver over the
// cell, docs/theory.md §9 + 10). What a table stores beside the inner samples and cells.
// Searches start at the inner values of the cell's two nodes (when Ok).
// Deterministic; one OuterSolver per call, so thread-safe per call.

#include "outer/outer_cells.h"
#include "solve/bound_result.h"
#include "outer/outer_solver.h"

#include <cstdint>
#include <string>
#include <vector>

namespace pullbounds::solve {

struct OuterEnvelope {
  std::vector<double> lower, upper;  // rad/m, one per cell (rho.size() - 1)
  std::vector<BoundStatus> status;
  long evaluations = 0;
  std::string message;  // first failure
};

// rho strictly increasing with steps < pi/2; inner_lo / inner_hi / inner_status
// per node (the sweep's point solves), used only as starting points.
OuterEnvelope outer_envelope(const mechanics::OuterSet& set, const std::vector<double>& rho,
                             const std::vector<double>& inner_lo, const std::vector<double>& inner_hi,
                             const std::vector<BoundStatus>& inner_status, const OuterOptions& options = {});

// Outer cells in the form tables store (the inner cells' form, cell_solver.h):
// per cell J_c of `rho`, upper_c(rho) = k0 + k1 sin(rho) >= omega_hi^cont(rho)
// and lower_c(rho) <= omega_lo^cont(rho) at every rho of J_c.
// - A cell touching a zero of sin (rho = 0, +-pi) takes the sine form of
//   OuterSolver::solve_sine (k0 = 0: it vanishes there, as the truth does, so a
//   fit with f(0) = 0 can dominate it); it is halved towards the zero until
//   its sine speed (2/d) S r_max is below 0.05 (the grid gains nodes, at most
//   kMaxOuterSineSplits per cell), the far half treated as any other cell.
// - Any other cell: the constant form (OuterSolver::solve over the cell); where
//   |sin| <= 0.5 on the cell the sine form is tried too and each side keeps
//   the tighter form (judged by the sum of its values at the cell's ends).
//   The sine searches target the constant form's break-even nu
//   (OuterSineTargets): a side that cannot beat it costs one certificate.
// Searches start from `start_lo` / `start_hi` (rad/m, one per cell of `rho`,
// e.g. the inner cells' extremes; any finite values are valid), moved by the
// last constant cell's outer-minus-start offset, or, where three constant
// cells of the same width precede a cell without a gap and that predicted
// better lately, at the quadratic extrapolation of their bounds. Starts
// change only the work.
inline constexpr int kMaxOuterSineSplits = 30;

struct OuterCells {
  // On the grid `rho` plus the nodes sine splitting added; kind Constant, or
  // Sine where a side uses the sine form; Ok cells carry a claim,
  // InfeasibleClass: the continuum class is empty.
  CellSet cells;
  long evaluations = 0;
  long sine_cells = 0;
  std::string message;  // first failure
};

OuterCells outer_cells(const mechanics::OuterSet& set, const std::vector<double>& rho,
                       const std::vector<double>& start_lo, const std::vector<double>& start_hi,
                       const OuterOptions& options = {});

}  // namespace pullbounds::solve
