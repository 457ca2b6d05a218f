#include "support/bound_checks.h"

#include "solve/frame_problem.h"

#include <algorithm>
#include <cmath>

namespace pullbounds::testing {

::testing::AssertionResult WellFormed(const mechanics::SupportSet& set, double rho,
                                      const solve::BoundResult& r, double slack) {
  if (r.status != solve::BoundStatus::Ok)
    return ::testing::AssertionFailure() << "status " << solve::to_string(r.status) << ": " << r.message;
  if (!(r.omega_lo <= r.omega_hi))
    return ::testing::AssertionFailure() << "omega_lo " << r.omega_lo << " > omega_hi " << r.omega_hi;
  const double w = solve::make_frame_problem(set, rho).bracket_end();
  const double a = std::min(0.0, w) - slack, b = std::max(0.0, w) + slack;
  if (r.omega_lo < a || r.omega_hi > b)
    return ::testing::AssertionFailure() << "[" << r.omega_lo << ", " << r.omega_hi << "] leaves the bracket ["
                                         << a << ", " << b << "]";
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult Contains(const solve::BoundResult& outer, const solve::BoundResult& inner,
                                    double slack) {
  if (outer.status != solve::BoundStatus::Ok || inner.status != solve::BoundStatus::Ok)
    return ::testing::AssertionFailure() << "status " << solve::to_string(outer.status) << " / "
                                         << solve::to_string(inner.status);
  if (inner.omega_lo < outer.omega_lo - slack || inner.omega_hi > outer.omega_hi + slack)
    return ::testing::AssertionFailure() << "[" << inner.omega_lo << ", " << inner.omega_hi << "] not inside ["
                                         << outer.omega_lo << ", " << outer.omega_hi << "]";
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult SameInterval(const solve::BoundResult& a, const solve::BoundResult& b, double tol) {
  if (a.status != b.status)
    return ::testing::AssertionFailure() << "status " << solve::to_string(a.status) << " vs "
                                         << solve::to_string(b.status) << " (" << a.message << b.message << ")";
  if (a.status != solve::BoundStatus::Ok) return ::testing::AssertionSuccess();
  if (std::abs(a.omega_lo - b.omega_lo) > tol || std::abs(a.omega_hi - b.omega_hi) > tol)
    return ::testing::AssertionFailure() << "[" << a.omega_lo << ", " << a.omega_hi << "] vs [" << b.omega_lo
                                         << ", " << b.omega_hi << "], tol " << tol;
  return ::testing::AssertionSuccess();
}

}  // namespace pullbounds::testing
