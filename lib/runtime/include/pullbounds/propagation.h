#pragma once
/// \file
/// Guaranteed orientation bounds along a pulling path (docs/theory.md §5).
///
/// theta (docs/theory.md §2) is the world angle of the vector contact -> CoP. Pulling the
/// contact along heading phi, the true orientation obeys
/// theta' = omega(theta - phi + pi) per metre for some omega inside the class's
/// bounds, and the bounds evolve as
///
///   u' = alpha_hat(u - phi + pi),   l' = beta_hat(l - phi + pi).
///
/// Because alpha_hat >= alpha >= omega >= beta >= beta_hat at every rho (any
/// bound the table proves), l(0) <= theta(0) <= u(0) implies l(s) <= theta(s)
/// <= u(s) for all s (comparison argument; the right-hand sides are
/// continuous). Two right-hand sides (PropagationOptions::rates):
///   Certified (default): the piecewise-linear bound of linear_bound.h above
///     the certified curves min(fit, cell envelope) (cell_envelope.h), whose
///     flow is computed exactly piece by piece (u' = p + q u has a closed
///     form): no step-size control, no error estimate to trust.
///   Fits: the fits resampled as conservative cubic tables (tabulated_curve.h:
///     shifted to the safe side by their certified interpolation error),
///     integrated by an embedded Dormand-Prince 5(4) method with step-size
///     control on the local error (absolute, radians), each step's estimate
///     added to the safe side.
/// Why not Dormand-Prince on the certified curves: they are kinked at every
/// cell node (~3500 per MIT curve), which its error estimate does not see
/// (make bench's 160 acrylic paths: at tolerance 1e-7 the interval missed the
/// 1e-12 solution on 108 paths, by up to 1.5e-5 rad). The first-order step of
/// the planner (pull_step.h) is for optimisation only. Angles are unwrapped: u, l
/// and theta are continuous reals, never wrapped to (-pi, pi]; the series are
/// 2 pi-periodic so rho needs no wrapping either. Thread-safe (pure).

#include "pullbounds/cell_envelope.h"
#include "pullbounds/linear_bound.h"
#include "pullbounds/path.h"
#include "pullbounds/table.h"
#include "pullbounds/tabulated_curve.h"

#include <string>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct OrientationInterval {
  double lower = 0;  ///< rad
  double upper = 0;  ///< rad
  double width() const { return upper - lower; }
};

/// Accuracy: a step is accepted when its local error estimate is <= tolerance
/// (rad, each bound), and the estimate is then added to the safe side (u up,
/// l down). The 1D flows preserve order, so the returned interval contains the
/// exact solution of the bound ODEs as far as the estimates do (they bound the
/// 4th-order solution's error; the 5th-order one is kept). Widening costs
/// about tolerance x (steps) rad over a path: ~2e-5 rad over 100 cm at 1e-7.
/// What is integrated (docs/theory.md §5 holds for both):
///   Fits: the conservative fits, Dormand-Prince with the error control above.
///   Certified: the continuous piecewise-linear bound of linear_bound.h below
///     min(fit, cell envelope) up to w^2 terms, integrated EXACTLY piece by
///     piece (closed-form flow; tolerance and initial_step are not used):
///     tighter near the equilibrium, and no error estimate to trust.
enum class Rates { Fits, Certified };
const char* to_string(Rates rates);  ///< "fits", "certified"

struct PropagationOptions {
  Rates rates = Rates::Certified;
  double tolerance = 1e-7;         ///< rad, local error per accepted step (each bound)
  double initial_step = 0.01;      ///< m, first trial step
  int max_steps_per_segment = 100000;
  /// Every broken rule as "PropagationOptions::field = value: rule" (empty:
  /// valid); propagate throws std::invalid_argument with all of them.
  std::vector<std::string> validate() const;
};

struct BoundsAlongPath {
  struct Node {
    double s = 0;       ///< distance pulled so far, m
    double x = 0, y = 0;  ///< contact position, world, m
    OrientationInterval bounds;
  };
  std::vector<Node> nodes;  ///< nodes[0] = the start, nodes[i] = after segment i-1
  int steps = 0;            ///< accepted Runge-Kutta steps (Rates::Certified: pieces traversed)
  int rejected = 0;         ///< rejected trial steps
  OrientationInterval final_bounds() const { return nodes.back().bounds; }
};

/// The bounds of one (contact, class), ready to propagate many paths: build
/// once (it tabulates both fits, ~1 ms), then propagate() is cheap.
/// Throws EmptyClassError (table.h) for an infeasible (empty) class.
class BoundPropagator {
 public:
  explicit BoundPropagator(const BoundCurves& curves, int cells = 4096);

  /// Integrates the bounds from `start` along `path`. Throws
  /// std::invalid_argument for start bounds with lower > upper, a negative
  /// length or a non-finite input; std::runtime_error if a segment needs more
  /// than max_steps_per_segment steps.
  BoundsAlongPath propagate(const ContactPoint& start, const OrientationInterval& start_bounds,
                            const std::vector<Segment>& path, const PropagationOptions& options = {}) const;

  /// The fits as tabulated (smooth: the planner's DDP model, pull_step.h).
  const TabulatedCurve& upper() const { return upper_.fit(); }  // >= alpha_hat
  const TabulatedCurve& lower() const { return lower_.fit(); }  // <= beta_hat
  /// The certified curves min(fit, cell envelope) resp. max (cell_envelope.h):
  /// bounds at every rho, never looser than the fits (evaluation: Python).
  const CertifiedCurve& certified_upper() const { return upper_; }
  const CertifiedCurve& certified_lower() const { return lower_; }
  /// What Rates::Certified integrates.
  const LinearBound& linear_upper() const { return linear_upper_; }
  const LinearBound& linear_lower() const { return linear_lower_; }

 private:
  CertifiedCurve upper_, lower_;
  LinearBound linear_upper_, linear_lower_;
};

/// One-off convenience: BoundPropagator(curves).propagate(...).
BoundsAlongPath propagate_bounds(const BoundCurves& curves, const ContactPoint& start,
                                 const OrientationInterval& start_bounds, const std::vector<Segment>& path,
                                 const PropagationOptions& options = {});

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END

