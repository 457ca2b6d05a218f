#pragma once
/// \file
/// Truncated Fourier series of a 2*pi-periodic bound curve (docs/theory.md §6),
/// plus two kink terms:
///
///   f(rho) = a[0] + sum_{k=1..K} ( a[k] cos(k rho) + b[k] sin(k rho) )
///          + kink_zero |sin(rho / 2)| + kink_pi |cos(rho / 2)|
///
/// The exact bound curves are continuous but not smooth at the two equilibria
/// rho = 0 and rho = pi (the one-sided slopes differ), so a pure series needs
/// a very high order there and cannot be both safe and zero at rho = 0. The
/// kink terms are 2*pi-periodic, smooth everywhere except at rho = 0
/// (|sin(rho/2)| ~ |rho|/2) and rho = pi (|cos(rho/2)| ~ |rho - pi|/2), and
/// carry exactly that jump of slope: kink_zero = f'(0+) - f'(0-), likewise at
/// pi. Tables of schema 1.0 have no kink terms (both 0).
///
/// rho in radians, f in radians per metre of contact travel. b[0] is stored
/// (always 0) so that a and b share indexing. Evaluation is O(K) with one
/// sincos and the angle-addition recurrence; it is thread-safe (const). At a
/// kink the derivative returned is the mean of the one-sided slopes.

#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct FourierSeries {
  std::vector<double> a;  ///< cosine coefficients a[0..K]
  std::vector<double> b;  ///< sine coefficients b[0..K], b[0] == 0
  double kink_zero = 0;   ///< coefficient of |sin(rho / 2)|
  double kink_pi = 0;     ///< coefficient of |cos(rho / 2)|

  int order() const { return a.empty() ? -1 : static_cast<int>(a.size()) - 1; }
  double value(double rho) const;
  double derivative(double rho) const;  ///< d f / d rho
  struct ValueAndDerivative {
    double value;
    double derivative;
  };
  ValueAndDerivative evaluate(double rho) const;
};

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
