#pragma once
// Dormand-Prince 5(4) for an autonomous system y' = f(y), y in R^n (n small,
// fixed), with local extrapolation (the 5th-order solution is kept) and the
// standard step-size rule h <- h min(5, max(0.2, 0.9 (tol / err)^(1/5))).
// Optional `widen` (+1, -1 or 0 per component): after each accepted step the
// component is moved by its local error estimate in that direction, so that
// a bound integrated this way errs on its safe side.
// Coefficients: Dormand & Prince, J. Comp. Appl. Math. 6 (1980), table 2.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace pullbounds::detail {

// h_new / h = clamp(0.9 (tol / err)^(1/5), 0.2, 5). The fifth root by the
// exponent-halving bit trick (within ~15%) and three Newton steps on
// q^5 = r (relative error < 1e-6): plenty for a step-size controller, and
// without pow(), which was a tenth of the step cost.
inline double step_factor(double tolerance, double err) {
  if (!(err > 0.0)) return 5.0;
  const double r = tolerance / err;
  if (r >= 1.0e4) return 5.0;   // 0.9 r^0.2 > 5 beyond r ~ 5300
  if (r <= 1.0e-4) return 0.2;  // 0.9 r^0.2 < 0.2 below r ~ 5e-4
  constexpr int64_t kOne = 0x3FF0000000000000;  // bits of 1.0
  int64_t bits;
  std::memcpy(&bits, &r, sizeof bits);
  bits = kOne + (bits - kOne) / 5;
  double q;
  std::memcpy(&q, &bits, sizeof q);
  for (int it = 0; it < 3; ++it) {
    const double q2 = q * q, q4 = q2 * q2;
    q -= (q4 * q - r) / (5.0 * q4);
  }
  return std::clamp(0.9 * q, 0.2, 5.0);
}

template <size_t N, class F>
std::array<double, N> dormand_prince(F&& f, std::array<double, N> y, double length, double tolerance,
                                     double& step_hint, int max_steps, int* steps, int* rejected,
                                     const std::array<double, N>* widen = nullptr) {
  using V = std::array<double, N>;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // e = b (5th order) - b* (4th order).
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  if (!(length >= 0.0)) throw std::invalid_argument("integration length must be >= 0");
  if (length == 0.0) return y;
  V k1 = f(y), k2, k3, k4, k5, k6, k7, z, y5;
  double done = 0.0;
  double h = std::min(std::max(step_hint, 1e-12 * length), length);
  int taken = 0;
  while (done < length) {
    if (++taken > max_steps)
      throw std::runtime_error("ODE integration needed more than " + std::to_string(max_steps) + " steps");
    const bool last = done + h >= length;
    if (last) h = length - done;
    for (size_t i = 0; i < N; ++i) z[i] = y[i] + h * (a21 * k1[i]);
    k2 = f(z);
    for (size_t i = 0; i < N; ++i) z[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    k3 = f(z);
    for (size_t i = 0; i < N; ++i) z[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    k4 = f(z);
    for (size_t i = 0; i < N; ++i) z[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    k5 = f(z);
    for (size_t i = 0; i < N; ++i)
      z[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    k6 = f(z);
    for (size_t i = 0; i < N; ++i) y5[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    k7 = f(y5);
    double err = 0.0;
    V local;
    for (size_t i = 0; i < N; ++i) {
      local[i] = std::abs(h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]));
      err = std::max(err, local[i]);
    }
    const double factor = step_factor(tolerance, err);
    if (err <= tolerance) {
      y = y5;
      k1 = k7;  // first same as last
      if (widen) {
        // Move each component by its error estimate to the side given (the
        // estimate bounds the 4th-order solution's error, so it overestimates
        // the kept 5th-order one's); k1 is re-evaluated at the moved point.
        for (size_t i = 0; i < N; ++i) y[i] += (*widen)[i] * local[i];
        k1 = f(y);
      }
      done = last ? length : done + h;
      if (steps) ++*steps;
      if (!last || factor < 1.0) step_hint = h * factor;  // a clipped last step says little
    } else {
      if (rejected) ++*rejected;
    }
    h *= factor;
  }
  return y;
}

}  // namespace pullbounds::detail

namespace pullbounds {

// One scalar ODE y' = f(y) over [0, length] with the same integrator as the
// bound propagation, for any callable f (the simulator and the
// convergence-distance report). Returns y(length); *steps / *rejected are
// incremented when given.
template <class F>
double integrate_autonomous(F&& f, double y0, double length, double tolerance, double& step_hint, int max_steps,
                            int* steps = nullptr, int* rejected = nullptr) {
  auto g = [&](const std::array<double, 1>& y) { return std::array<double, 1>{f(y[0])}; };
  return detail::dormand_prince<1>(g, std::array<double, 1>{y0}, length, tolerance, step_hint, max_steps, steps,
                                   rejected)[0];
}

}  // namespace pullbounds
