#pragma once
/// \file
/// The two angle constants every part of pullbounds shares, defined once.

namespace pullbounds {

inline constexpr double kPi = 3.14159265358979323846;

/// |sin rho| at or below this is rho = 0 or pi as doubles (a few ulps of pi):
/// the CoP lies on the pull line (docs/theory.md §4: Omega = {0}) and the fits' kink
/// terms take the mean of their one-sided slopes there.
inline constexpr double kPullLineSine = 1e-15;

}  // namespace pullbounds
