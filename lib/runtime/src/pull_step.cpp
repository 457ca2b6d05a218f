#include "pullbounds/pull_step.h"
#include "pullbounds/angles.h"

#include <cmath>

namespace pullbounds {
namespace {

struct ValueSlope {
  double value, derivative;
};

PullState step(const ValueSlope& a, const ValueSlope& b, const PullState& X, const PullControl& U,
               PullStepJacobians* jac) {
  const double d = U[0], phi = U[1];
  const double c = std::cos(phi), s = std::sin(phi);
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

}  // namespace

PullState pull_step(const BoundCurves& curves, const PullState& X, const PullControl& U, PullStepJacobians* jac) {
  const auto a = curves.upper.evaluate(X[2] - U[1] + kPi);
  const auto b = curves.lower.evaluate(X[3] - U[1] + kPi);
  return step({a.value, a.derivative}, {b.value, b.derivative}, X, U, jac);
}

PullState pull_step(const TabulatedCurve& upper, const TabulatedCurve& lower, const PullState& X,
                    const PullControl& U, PullStepJacobians* jac) {
  ValueSlope a, b;
  a.value = upper.evaluate(X[2] - U[1] + kPi, a.derivative);
  b.value = lower.evaluate(X[3] - U[1] + kPi, b.derivative);
  return step(a, b, X, U, jac);
}

}  // namespace pullbounds
