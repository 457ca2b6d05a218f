#pragma once
/// \file
/// Which side of a bound interval: Upper is alpha = omega_hi (a bound from
/// above, made larger to be safe), Lower is beta = omega_lo (from below, made
/// smaller). One type for every part of the library that works on one side:
/// the cells' domination proofs, the tabulated and piecewise-linear bounds,
/// the fitter, the cell solver's node problems and the point solvers' ends.

#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

enum class BoundSide { Upper, Lower };

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
