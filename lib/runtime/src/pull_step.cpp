#include "pullbounds/pull_step.h"

#include <cmath>

namespace pullbounds {

PullState pull_step(const BoundCurves& curves, const PullState& X, const PullControl& U, PullStepJacobians* jac) {
  const double d = U[0], phi = U[1];
  const double c = std::cos(phi), s = std::sin(phi);
  const auto a = curves.upper.evaluate(X[2] - phi + M_PI);
  const auto b = curves.lower.evaluate(X[3] - phi + M_PI);
  PullState next;
  next << X[0] + d * c, X[1] + d * s, X[2] + d * a.value, X[3] + d * b.value, X[4] + d;
  if (jac) {
    jac->A.setIdentity();
    jac->A(2, 2) += d * a.derivative;
    jac->A(3, 3) += d * b.derivative;
    jac->B << c, -d * s,
              s, d * c,
              a.value, -d * a.derivative,
              b.value, -d * b.derivative,
              1.0, 0.0;
  }
  return next;
}

}  // namespace pullbounds
