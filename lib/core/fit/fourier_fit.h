#pragma once
// Fourier fits of a bound curve (SPEC section 6).
//
// least_squares: the paper's plain least-squares fit of order K.
// conservative (default): the series plus the two kink terms of
//   pullbounds/fourier.h, passing through f(0) = 0 (the stable equilibrium is
//   kept) and constrained to the safe side of the samples (upper: f >= alpha,
//   lower: f <= beta) by an active-set method: solve the equality-constrained
//   least squares, drop a row whose multiplier has the wrong sign (not
//   binding), else add the worst violated sample as an equality
//   f(rho_i) = y_i, repeat. The check grid
//   (check_factor x denser, direct solves) is then tested; its worst
//   violation is added the same way ("widened") and the fit repeated. If the
//   active set outgrows the coefficients (or 200 rounds pass), the order
//   falls back to least squares through f(0) = 0 lifted to the safe side by
//   t |sin(rho/2)| (zero at 0, so the equilibrium is still kept). Safe means within kSafetySlack (relative) on
//   samples and check grid. Caveat: this minimises the squared gap subject to
//   safety, not the worst gap (the minimax LP).
//   Why kinks: the exact curves are continuous but have a corner at rho = 0
//   (one-sided slopes e.g. -32 and -7.9 rad/m/rad for the smoke square) and
//   at rho = pi; no smooth function is both safe and zero at such a corner,
//   and a pure series converges slowly (coefficients ~ 1/k^2).
// K is the smallest order in [min_order, max_order] whose worst error on the
// check grid is within `tolerance`; if none is, the order with the smallest
// check error is used and `within_tolerance` is false. least_squares is the
// paper's plain series (no kink terms, f(0) free). Pure function: thread-safe.

#include "config/config.h"
#include "pullbounds/fourier.h"

#include <string>
#include <vector>

namespace pullbounds::fit {

enum class Side { Upper, Lower };

inline constexpr double kSafetySlack = 1e-12;  // relative to 1 + max |y|

struct CurveFit {
  bool ok = false;
  bool within_tolerance = false;
  FourierSeries series;
  double max_error_samples = 0;   // max |f - y| over samples, rad/m
  double max_error_check = 0;     // max |f - y| over the check grid, rad/m
  double max_violation_check = 0; // max of (y - f) upper / (f - y) lower over samples and check grid
  double safety_slack = 0;        // the slack "safe" was judged with: kSafetySlack (1 + max |y|)
  int check_points = 0;
  bool safe() const { return max_violation_check <= safety_slack; }
  int widen_rounds = 0;           // active-set rounds; -1 = shifted least squares
  std::string message;
};

CurveFit fit_curve(const std::vector<double>& rho, const std::vector<double>& y,
                   const std::vector<double>& rho_check, const std::vector<double>& y_check, Side side,
                   const config::FitOptions& options);

}  // namespace pullbounds::fit
