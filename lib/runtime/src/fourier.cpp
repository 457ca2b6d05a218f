#include "pullbounds/fourier.h"

#include "pullbounds/angles.h"

#include <cmath>

namespace pullbounds {

FourierSeries::ValueAndDerivative FourierSeries::evaluate(double rho) const {
  const int K = order();
  if (K < 0) return {0.0, 0.0};
  // Two interleaved angle-addition chains (odd and even k, each stepping by
  // 2 rho) halve the dependency-chain latency of the single recurrence.
  const double c1 = std::cos(rho), s1 = std::sin(rho);
  const double c2 = c1 * c1 - s1 * s1, s2 = 2.0 * s1 * c1;  // cos 2rho, sin 2rho
  double co = c1, so = s1;    // k odd:  cos k rho, sin k rho, starting at k = 1
  double ce = c2, se = s2;    // k even: starting at k = 2
  double value = a[0], deriv = 0.0;
  double value2 = 0.0, deriv2 = 0.0;
  int k = 1;
  for (; k + 1 <= K; k += 2) {
    value += a[k] * co + b[k] * so;
    deriv += k * (b[k] * co - a[k] * so);
    value2 += a[k + 1] * ce + b[k + 1] * se;
    deriv2 += (k + 1) * (b[k + 1] * ce - a[k + 1] * se);
    const double con = co * c2 - so * s2, son = so * c2 + co * s2;
    const double cen = ce * c2 - se * s2, sen = se * c2 + ce * s2;
    co = con;
    so = son;
    ce = cen;
    se = sen;
  }
  if (k == K) {
    value += a[k] * co + b[k] * so;
    deriv += k * (b[k] * co - a[k] * so);
  }
  value += value2;
  deriv += deriv2;
  if (kink_zero != 0.0 || kink_pi != 0.0) {
    // hs = |sin(rho/2)|, hc = |cos(rho/2)| from cos rho without cancellation:
    // the larger one from (1 -+ cos rho) / 2, the smaller from hs hc = |sin rho| / 2.
    // Slopes: d hs / d rho = sgn(sin rho) hc / 2, d hc / d rho = -sgn(sin rho) hs / 2.
    double hs, hc;
    if (c1 > 0.0) {
      hc = std::sqrt(0.5 * (1.0 + c1));
      hs = std::abs(s1) / (2.0 * hc);
    } else {
      hs = std::sqrt(0.5 * (1.0 - c1));
      hc = std::abs(s1) / (2.0 * hs);
    }
    // |sin rho| <= kPullLineSine is a kink (rho = 0 or pi as doubles; the
    // solvers snap it too): the mean of the one-sided slopes.
    const double sgn = s1 > kPullLineSine ? 0.5 : (s1 < -kPullLineSine ? -0.5 : 0.0);
    value += kink_zero * hs + kink_pi * hc;
    deriv += sgn * (kink_zero * hc - kink_pi * hs);
  }
  return {value, deriv};
}

double FourierSeries::value(double rho) const { return evaluate(rho).value; }
double FourierSeries::derivative(double rho) const { return evaluate(rho).derivative; }

}  // namespace pullbounds
