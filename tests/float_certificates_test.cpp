// Property test of cells/float_certificates.h: over random cells (anywhere in
// [-pi, pi], straddling 0 or pi/2 or not, coefficients of every scale and
// sign, zeros), every rounded certificate is a float32 value, lies on the
// safe side of the original at EVERY rho of its cell, loosens by at most a
// few float32 ulps, and keeps zeros zero. "Every rho" is exact here, not
// sampled: the difference (k0' - k0) + (k1' - k1) s is linear in s =
// sin(rho), so its minimum over the cell is at an end of the range of sin
// over the cell, which is computed from the ends and the interior extrema
// +-pi/2 (in long double).

#include "cells/float_certificates.h"
#include "pullbounds/angles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using pullbounds::BoundStatus;
using pullbounds::CellKind;
using pullbounds::CellSet;
using pullbounds::kPi;

// [min, max] of sin over [a, b] (b - a < pi), in long double.
void sin_range(double a, double b, long double* lo, long double* hi) {
  const long double sa = std::sin(static_cast<long double>(a)), sb = std::sin(static_cast<long double>(b));
  *lo = std::min(sa, sb);
  *hi = std::max(sa, sb);
  const long double half_pi = 1.5707963267948966192313216916397514L;
  if (a <= half_pi && half_pi <= b) *hi = 1.0L;
  if (a <= -half_pi && -half_pi <= b) *lo = -1.0L;
}

bool is_float(double x) { return static_cast<double>(static_cast<float>(x)) == x; }

double random_coefficient(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 9), scale(-12, 6);
  const int k = kind(rng);
  if (k == 0) return 0.0;
  if (k == 1) return static_cast<double>(static_cast<float>(u(rng)));  // already a float
  return u(rng) * std::pow(10.0, scale(rng));
}

TEST(FloatCertificates, SafeOnTheWholeCellFloatValuedAndTight) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> start(-kPi, kPi), width(1e-9, 1.0);
  std::uniform_int_distribution<int> pin(0, 5);
  int straddling = 0, one_sign = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    double a = start(rng);
    double b = std::min(kPi, a + width(rng));
    const int p = pin(rng);  // cells that end exactly at a zero of sin, as the tables' do
    if (p == 0) a = 0.0, b = std::max(b, 1e-6);
    if (p == 1) b = 0.0, a = std::min(a, -1e-6);
    if (p == 2) b = kPi, a = std::min(a, kPi - 1e-6);
    if (p == 3) a = -kPi, b = std::max(b, -kPi + 1e-6);
    if (!(a < b)) continue;
    CellSet cells;
    cells.rho = {a, b};
    cells.upper = {random_coefficient(rng), random_coefficient(rng)};
    cells.lower = {random_coefficient(rng), random_coefficient(rng)};
    cells.kind = {CellKind::Affine};
    cells.status = {BoundStatus::Ok};
    const CellSet original = cells;
    pullbounds::cells::round_certificates_to_float(cells);
    long double slo, shi;
    sin_range(a, b, &slo, &shi);
    (slo < 0 && shi > 0 ? straddling : one_sign)++;
    for (int side = 0; side < 2; ++side) {
      const double* k = side == 0 ? &cells.upper[0] : &cells.lower[0];
      const double* o = side == 0 ? &original.upper[0] : &original.lower[0];
      const double sign = side == 0 ? 1.0 : -1.0;  // the safe direction
      SCOPED_TRACE(::testing::Message() << "cell [" << a << ", " << b << "] side " << side << " k " << o[0]
                                        << " " << o[1] << " -> " << k[0] << " " << k[1]);
      ASSERT_TRUE(is_float(k[0]) && is_float(k[1]));
      for (long double s : {slo, shi}) {
        const long double gain = sign * ((static_cast<long double>(k[0]) - o[0]) +
                                         (static_cast<long double>(k[1]) - o[1]) * s);
        ASSERT_GE(gain, 0.0L);
        // At most ~3 float32 ulps of the coefficients (the straddling case
        // moves k1's rounding error into k0).
        const long double ulp = std::ldexp(1.0L, -23) * (std::abs(o[0]) + std::abs(o[1])) + 1e-44L;
        ASSERT_LE(gain, 3.0L * ulp);
      }
      if (o[0] == 0.0 && !(slo < 0 && shi > 0)) {
        EXPECT_EQ(k[0], 0.0);  // sine cells stay sine cells
      }
      if (o[1] == 0.0) {
        EXPECT_EQ(k[1], 0.0);  // constant cells stay constant
      }
    }
  }
  EXPECT_GT(straddling, 1000);
  EXPECT_GT(one_sign, 1000);
}

TEST(FloatCertificates, LeavesUncertifiedAndOutOfRangeCellsAlone) {
  CellSet cells;
  cells.rho = {0.1, 0.2, 0.3};
  cells.upper = {0.1, 0.3, 1e300, 0.1};
  cells.lower = {0.1, 0.3, -1e300, 0.1};
  cells.kind = {CellKind::Affine, CellKind::Affine};
  cells.status = {BoundStatus::Failed, BoundStatus::Ok};
  const CellSet original = cells;
  pullbounds::cells::round_certificates_to_float(cells);
  EXPECT_EQ(cells.upper, original.upper);
  EXPECT_EQ(cells.lower, original.lower);
}

}  // namespace
