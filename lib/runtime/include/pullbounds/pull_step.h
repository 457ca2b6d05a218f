#pragma once
/// \file
/// The planner's first-order pulling step (docs/theory.md §7) and its Jacobians.
/// State X = (x, y, u, l, h): contact position (m), upper and lower orientation
/// bounds (rad, unwrapped), distance pulled (m). Control U = (d, phi): segment
/// length (m) and world heading (rad).
///
///   x+ = x + d cos phi,              y+ = y + d sin phi,
///   u+ = u + d alpha_hat(u - phi + pi),  l+ = l + d beta_hat(l - phi + pi),
///   h+ = h + d.
///
/// For optimisation only: the guarantee comes from propagate_bounds().

#include "pullbounds/table.h"
#include "pullbounds/tabulated_curve.h"

#include <Eigen/Core>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

using PullState = Eigen::Matrix<double, 5, 1>;
using PullControl = Eigen::Vector2d;

struct PullStepJacobians {
  Eigen::Matrix<double, 5, 5> A;  ///< d X+ / d X
  Eigen::Matrix<double, 5, 2> B;  ///< d X+ / d U
};

/// Returns X+; fills *jac when given. Thread-safe (pure).
PullState pull_step(const BoundCurves& curves, const PullState& X, const PullControl& U,
                    PullStepJacobians* jac = nullptr);
/// The same with the fits' conservative tables (what the planner optimises with).
PullState pull_step(const TabulatedCurve& upper, const TabulatedCurve& lower, const PullState& X,
                    const PullControl& U, PullStepJacobians* jac = nullptr);

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
