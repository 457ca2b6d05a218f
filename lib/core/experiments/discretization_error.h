#pragma once
// The discretisation error of the inner bounds (docs/theory.md §10): for every object,
// contact and class of a config, at a subsample of its rho grid, the inner
// (discrete, docs/theory.md §3-§4) interval and the outer interval of the continuous
// object (outer/outer_solver.h), and per family and class the distribution
// of the difference.
//
// Per configuration the error is reported as the width difference
//   e = (outer_hi - outer_lo) - (omega_hi - omega_lo)     (rad/m)
// and relative to the inner width. For exact and Peshkin e >= 0 (the inner
// interval lies inside the outer one) and bounds how far the discrete bound
// can be from the real object's. For the fraction class the discrete model
// is not a subset of the continuum class, so e can be negative (the discrete
// interval is then WIDER than the continuum's outer one on some end).
// Deterministic: each task (object, contact, class) has its own solvers.

#include "config/config.h"

#include <string>
#include <vector>

namespace pullbounds::experiments {

struct DiscretizationRow {
  std::string object, family, bound_class;
  int contact = 0;
  double rho = 0.0;                      // rad
  std::string status, outer_status;      // solve::to_string
  double omega_lo = 0, omega_hi = 0;     // rad/m, inner
  double outer_lo = 0, outer_hi = 0;     // rad/m, outer (continuous object)
  int outer_evaluations = 0;
  double outer_seconds = 0;
  bool usable() const { return status == "ok" && outer_status == "ok"; }
};

struct DiscretizationSummary {
  std::string family, bound_class;
  int n = 0;                           // usable rows
  int negative = 0;                    // rows with e < 0 (outer narrower than inner on some end)
  double median = 0, p95 = 0;          // e, rad/m
  double median_relative = 0, p95_relative = 0;  // e / inner width
};

struct DiscretizationOptions {
  int every = 10;       // every k-th rho of the config grid (1..100000)
  int threads = 0;      // 0: all cores
  double outer_tolerance = 1e-6;  // rad/m
  std::string label;    // family of objects not named NAME_NN (default: config name in capitals)
};

// Throws std::invalid_argument on bad options. `progress(done, total)` is
// called from one thread at a time.
std::vector<DiscretizationRow> discretization_error(const config::Config& config, const DiscretizationOptions& options,
                                                    void (*progress)(size_t, size_t, void*) = nullptr,
                                                    void* progress_data = nullptr);

std::vector<DiscretizationSummary> summarize(const std::vector<DiscretizationRow>& rows);

// Table I (docs/theory.md §5: distance to converge from rho = 90 to 1 degree) from the
// rows themselves: per configuration the rows at 0 <= rho <= pi/2 joined
// linearly (experiments/convergence_distance.h), once with the inner bounds
// and once with the outer ones, so that the two columns differ only by the
// bounds (the coarse rho of the rows costs both the same interpolation
// error; the sample-grid Table I is pullbounds-report's). A configuration
// counts when every row of that range is usable, its distances are the mean
// and sample standard deviation over the converged ones (m).
struct DiscretizationTable1 {
  std::string family, bound_class;
  int configurations = 0;                     // with every row usable
  int inner_converged[2] = {0, 0}, outer_converged[2] = {0, 0};  // upper, lower
  double inner_mean[2] = {0, 0}, inner_sd[2] = {0, 0};
  double outer_mean[2] = {0, 0}, outer_sd[2] = {0, 0};
};
std::vector<DiscretizationTable1> table1_from_rows(const std::vector<DiscretizationRow>& rows);
std::string table1_markdown(const std::vector<DiscretizationTable1>& t);

// CSV (object,family,contact,class,rho,status,omega_lo,omega_hi,outer_status,outer_lo,outer_hi,
// outer_evaluations,outer_seconds) and a markdown table of the summaries.
std::string discretization_csv(const std::vector<DiscretizationRow>& rows);
std::string discretization_markdown(const std::vector<DiscretizationSummary>& summaries, const std::string& title);

}  // namespace pullbounds::experiments
