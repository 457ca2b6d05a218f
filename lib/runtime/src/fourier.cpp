#include "pullbounds/fourier.h"

#include <cmath>

namespace pullbounds {

FourierSeries::ValueAndDerivative FourierSeries::evaluate(double rho) const {
  const int K = order();
  if (K < 0) return {0.0, 0.0};
  const double c1 = std::cos(rho), s1 = std::sin(rho);
  double ck = 1.0, sk = 0.0;  // cos(k rho), sin(k rho) by angle addition
  double value = a[0], deriv = 0.0;
  for (int k = 1; k <= K; ++k) {
    const double c = ck * c1 - sk * s1;
    const double s = sk * c1 + ck * s1;
    ck = c;
    sk = s;
    value += a[k] * ck + b[k] * sk;
    deriv += k * (b[k] * ck - a[k] * sk);
  }
  return {value, deriv};
}

double FourierSeries::value(double rho) const { return evaluate(rho).value; }
double FourierSeries::derivative(double rho) const { return evaluate(rho).derivative; }

}  // namespace pullbounds
