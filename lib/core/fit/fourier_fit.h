#pragma once
// Fourier fits of a bound curve (docs/theory.md §6).
//
// least_squares: the paper's plain least-squares fit of order K.
// conservative (default): the series plus the two kink terms of
//   pullbounds/fourier.h, with f(0) = 0 eliminated from the unknowns (the
//   stable equilibrium is kept exactly), least squares on the samples subject
//   to the safe side of a set of constraint points (upper: f >= target, lower:
//   f <= target): a strictly convex QP solved by the dual active-set method
//   (dual_qp.h). Without cells the targets are the check grid's direct solves
//   (safe at those points only); with cells see fit_curve below (safe at every
//   rho, proven). If the QP fails, the order falls back to least squares
//   through f(0) = 0 lifted to the safe side by t |sin(rho/2)| (zero at 0).
//   Safe means within kSafetySlack (relative). Caveat: this minimises the
//   squared gap subject to safety, not the worst gap.
//   Why kinks: the exact curves are continuous but have a corner at rho = 0
//   (one-sided slopes e.g. -32 and -7.9 rad/m/rad for the smoke square) and
//   at rho = pi; no smooth function is both safe and zero at such a corner,
//   and a pure series converges slowly (coefficients ~ 1/k^2).
// Order selection: see fit_curve. least_squares is the
// paper's plain series (no kink terms, f(0) free). Pure function: thread-safe.

#include "pullbounds/bound_side.h"
#include "fit/fit_options.h"
#include "pullbounds/cell_domination.h"
#include "pullbounds/fourier.h"

#include <string>
#include <vector>

namespace pullbounds::fit {

using Side = pullbounds::BoundSide;  // pullbounds/bound_side.h

inline constexpr double kSafetySlack = 1e-12;  // relative to 1 + max |y|

enum class FitStatus {
  Fitted,    // a series: least squares, or conservative and proven safe (safe())
  Unproven,  // conservative series not proven on the safe side: never to be stored
  Failed,    // no series (message says why)
};
const char* to_string(FitStatus status);  // "fitted", "unproven", "failed"

struct CurveFit {
  FitStatus status = FitStatus::Failed;
  bool usable() const { return status == FitStatus::Fitted; }
  bool within_tolerance = false;
  FourierSeries series;
  double max_error_samples = 0;   // max |f - y| over samples, rad/m
  double max_error_check = 0;     // max |f - y| over the check grid, rad/m
  double max_violation_check = 0; // max of (y - f) upper / (f - y) lower over samples and check grid
  double safety_slack = 0;        // the slack "safe" was judged with: kSafetySlack (1 + max |y|)
  int check_points = 0;
  // Certified cells given: the fit is proven to dominate every certified cell
  // on its whole interval (pullbounds/cell_domination.h); min_cell_margin is
  // the smallest proven lower bound of the gap (rad/m).
  bool cells_given = false;
  bool dominates_cells = false;
  double min_cell_margin = 0;
  bool safe() const {
    return max_violation_check <= safety_slack && (!cells_given || dominates_cells);
  }
  std::string message;
};

// With `cells` (conservative method), the fit must dominate the `side`
// certificate of every certified cell: constraints at the cell nodes (the larger of the two adjacent
// certificates, smaller for Lower), then the rigorous check; each interval it
// cannot prove adds a constraint at its midpoint with the margin the proof
// needs (M2 w^2 / 8 plus the deficit), up to kDominationRounds; if that does
// not converge, the fit is lifted by t |sin(rho/2)| (t doubling: the gap and
// the slope at 0 grow with t, so this terminates) until the check passes.
// Order: K = max_order first; if it is within tolerance, the smallest K
// within tolerance by bisection (assuming the error falls with K; every
// candidate is checked in full either way).
// Throws std::invalid_argument listing every rule `options` breaks (FitOptions::validate).
CurveFit fit_curve(const std::vector<double>& rho, const std::vector<double>& y,
                   const std::vector<double>& rho_check, const std::vector<double>& y_check, Side side,
                   const FitOptions& options, const CellSet* cells = nullptr);

}  // namespace pullbounds::fit
