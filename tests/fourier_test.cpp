// FourierSeries::evaluate (interleaved angle-addition recurrences) against the
// direct sum of cos(k rho) and sin(k rho), for every order 0..31 (odd and even).
#include "pullbounds/fourier.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(FourierSeries, MatchesTheDirectSumForEveryOrder) {
  for (int K = 0; K <= 31; ++K) {
    pullbounds::FourierSeries f;
    for (int k = 0; k <= K; ++k) {
      f.a.push_back(std::sin(1.0 + k));
      f.b.push_back(k ? std::cos(2.0 * k) : 0.0);
    }
    EXPECT_EQ(f.order(), K);
    for (double r = -3.2; r < 3.2; r += 0.01) {
      double v = f.a[0], d = 0;
      for (int k = 1; k <= K; ++k) {
        v += f.a[k] * std::cos(k * r) + f.b[k] * std::sin(k * r);
        d += k * (f.b[k] * std::cos(k * r) - f.a[k] * std::sin(k * r));
      }
      const auto e = f.evaluate(r);
      ASSERT_NEAR(e.value, v, 1e-12) << "K " << K << " rho " << r;
      ASSERT_NEAR(e.derivative, d, 1e-12 * (1 + K)) << "K " << K << " rho " << r;
    }
  }
}

TEST(FourierSeries, EmptySeriesIsZero) {
  const pullbounds::FourierSeries f;
  EXPECT_EQ(f.order(), -1);
  EXPECT_EQ(f.value(1.0), 0.0);
}

// The kink terms against std::abs(std::sin(rho / 2)) and std::abs(std::cos(rho / 2))
// directly, their slopes against central differences away from the kinks, and
// the one-sided slopes at the kinks: the jump there equals the coefficient.
TEST(FourierSeries, KinkTermsMatchTheirDefinitionAndCarryTheSlopeJump) {
  pullbounds::FourierSeries f;
  f.a = {0.3, -0.2, 0.1};
  f.b = {0.0, 0.5, -0.25};
  f.kink_zero = 1.7;
  f.kink_pi = -0.9;
  auto direct = [&](double r) {
    return f.a[0] + f.a[1] * std::cos(r) + f.b[1] * std::sin(r) + f.a[2] * std::cos(2 * r) + f.b[2] * std::sin(2 * r) +
           f.kink_zero * std::abs(std::sin(r / 2)) + f.kink_pi * std::abs(std::cos(r / 2));
  };
  for (double r = -7.0; r < 7.0; r += 0.0137) {
    EXPECT_NEAR(f.value(r), direct(r), 1e-13) << r;
    const double h = 1e-6;
    if (std::abs(std::sin(r)) > 1e-3) {
      EXPECT_NEAR(f.derivative(r), (direct(r + h) - direct(r - h)) / (2 * h), 1e-7) << r;
    }
  }
  // Near the kinks the value stays accurate (no cancellation in 1 - cos rho).
  for (double r : {1e-12, -3e-9, 2e-7}) EXPECT_NEAR(f.value(r) - direct(0.0), direct(r) - direct(0.0), 1e-15) << r;
  const double h = 1e-7;
  for (double k : {0.0, M_PI}) {
    const double right = (direct(k + h) - direct(k)) / h, left = (direct(k) - direct(k - h)) / h;
    EXPECT_NEAR(right - left, k == 0.0 ? f.kink_zero : f.kink_pi, 1e-5) << k;
    EXPECT_NEAR(f.derivative(k), 0.5 * (left + right), 1e-5) << k;
  }
}
