#pragma once
// The fit stage: Fourier fits (fourier_fit.h) of both bounds of every
// (object, contact, class) of a complete sweep, the samples taken from its
// dense grid (every check_factor-th point). With fit.dominate = outer each
// fit is proven on the safe side of the union of the inner and the outer
// cells (cells/cell_union.h). Fits run in parallel (OpenMP); each writes its
// own slot, so the result is bit-identical at any thread count.
//
// Throws std::runtime_error naming object, contact, class and bound when the
// sweep does not belong to the config, is partial, a class is neither solved
// everywhere nor empty everywhere, or a conservative fit is not proven safe.

#include "config/config.h"
#include "fit/fourier_fit.h"
#include "pullbounds/cell_set.h"
#include "sweep/sweep.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace pullbounds::fit {

struct TaskFit {
  bool feasible = false;              // false: the class is empty here (no fits)
  std::vector<double> lo, hi;         // the samples, rad/m
  std::vector<BoundStatus> status;    // per sample
  CurveFit upper, lower;              // when feasible
};

struct FitSummary {
  int curves = 0;
  int infeasible_curves = 0;        // (contact, class) pairs whose class is empty, x2 bounds
  int over_tolerance = 0;           // fits whose check error exceeds fit.tolerance at max_order
  double worst_error_check = 0.0;   // rad/m
  int max_order_used = 0;
  // One line, e.g. "12 curves (0 in empty classes skipped), K <= 14, worst
  // fit error on the check grid 0.0123 rad/m, 0 over fit.tolerance".
  std::string BriefReport() const;
};
std::ostream& operator<<(std::ostream& os, const FitSummary& s);

struct SweepFits {
  std::vector<TaskFit> tasks;  // in sweep task order
  FitSummary summary;
};

// `progress` (optional) is called from one thread at a time with (tasks
// fitted, tasks).
SweepFits fit_sweep(const config::Config& config, const sweep::SweepResult& sweep, int threads,
                    const sweep::Progress& progress = {});

}  // namespace pullbounds::fit
