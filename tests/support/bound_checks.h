#pragma once
// Reusable property checks on a bound result (docs/theory.md §3-§4).

#include "mechanics/support_set.h"
#include "solve/bound_result.h"

#include <gtest/gtest.h>

namespace pullbounds::testing {

// lo <= hi, both inside the bisector bracket [min(0,w), max(0,w)] widened by `slack`.
::testing::AssertionResult WellFormed(const mechanics::SupportSet& set, double rho,
                                      const solve::BoundResult& r, double slack);
// inner within outer, up to `slack` at each end.
::testing::AssertionResult Contains(const solve::BoundResult& outer, const solve::BoundResult& inner,
                                    double slack);
// Both ends within `tol` of the other result's.
::testing::AssertionResult SameInterval(const solve::BoundResult& a, const solve::BoundResult& b, double tol);

}  // namespace pullbounds::testing
