#pragma once
// Truncated Fourier series of a 2*pi-periodic bound curve (SPEC section 6):
//
//   f(rho) = a[0] + sum_{k=1..K} ( a[k] cos(k rho) + b[k] sin(k rho) )
//
// rho in radians, f in radians per metre of contact travel. b[0] is stored
// (always 0) so that a and b share indexing. Evaluation is O(K) with one
// sincos and the angle-addition recurrence; it is thread-safe (const).

#include <vector>

namespace pullbounds {

struct FourierSeries {
  std::vector<double> a;  // cosine coefficients a[0..K]
  std::vector<double> b;  // sine coefficients b[0..K], b[0] == 0

  int order() const { return a.empty() ? -1 : static_cast<int>(a.size()) - 1; }
  double value(double rho) const;
  double derivative(double rho) const;  // d f / d rho
  struct ValueAndDerivative {
    double value;
    double derivative;
  };
  ValueAndDerivative evaluate(double rho) const;
};

}  // namespace pullbounds
