#pragma once
// Shared by the runtime curve tests: the names they use, a BoundCurves of
// given fits, and omega(rho) = -k sin(rho) as a series.

#include "pullbounds/cell_envelope.h"
#include "pullbounds/cell_set.h"
#include "pullbounds/fourier.h"
#include "pullbounds/linear_bound.h"
#include "pullbounds/path.h"
#include "pullbounds/table.h"

namespace pullbounds::testing::curve_fixtures {

using pullbounds::BoundCurves;
using pullbounds::FourierSeries;
using pullbounds::Segment;
using pullbounds::CellEnvelope;
using pullbounds::CertifiedCurve;
using RandomCells = pullbounds::CellSet;
using pullbounds::LinearBound;

inline BoundCurves curves(const FourierSeries& upper, const FourierSeries& lower) {
  BoundCurves c;
  c.class_key = "test";
  c.feasible = true;
  c.upper = upper;
  c.lower = lower;
  return c;
}

// omega(rho) = -k sin(rho): rho' = -k sin rho has tan(rho/2) = tan(rho0/2) exp(-k s).
inline FourierSeries sine_curve(double k) {
  FourierSeries f;
  f.a = {0.0, 0.0};
  f.b = {0.0, -k};
  return f;
}

}  // namespace pullbounds::testing::curve_fixtures
