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
