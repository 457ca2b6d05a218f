#include "cells/float_certificates.h"

#include "mechanics/sin_range.h"

#include <cfloat>
#include <cmath>
#include <limits>

namespace pullbounds::cells {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool fits_float(double x) { return std::isfinite(x) && std::abs(x) <= static_cast<double>(FLT_MAX) * 0.5; }

// The smallest float32 value >= x (x within float32's range).
double float_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return static_cast<double>(f);
}

// The largest float32 value <= x.
double float_down(double x) { return -float_up(-x); }

// One side's certificate (k[0], k[1]) on [a, b]; up: the side is an upper
// bound (the line may only rise), else a lower bound (it may only fall).
void round_side(double* k, double a, double b, bool up) {
  if (!fits_float(k[0]) || !fits_float(k[1])) return;
  double slo, shi;
  mechanics::sin_range(a, b, slo, shi);
  double k0 = k[0], k1 = k[1];
  if (slo >= 0.0 || shi <= 0.0) {
    // sin keeps one sign: k1 moves in the direction that moves k1 sin(rho) outward.
    const bool raise_k1 = up == (slo >= 0.0);  // upper and sin >= 0, or lower and sin <= 0
    k1 = raise_k1 ? float_up(k1) : float_down(k1);
  } else {
    // sin changes sign: k1 to nearest, its error |k1 - k1'| (exact, Sterbenz)
    // moved into k0, rounded outward by one double ulp before the float rounding.
    k1 = static_cast<double>(static_cast<float>(k[1]));
    const double moved = std::abs(k[1] - k1);
    if (moved > 0.0) k0 = up ? std::nextafter(k0 + moved, kInf) : std::nextafter(k0 - moved, -kInf);
  }
  k[0] = up ? float_up(k0) : float_down(k0);
  k[1] = k1;
}

}  // namespace

void round_certificates_to_float(CellSet& cells) {
  for (size_t c = 0; c < cells.size(); ++c) {
    if (!cells.certified(c)) continue;
    const double a = cells.rho[c], b = cells.rho[c + 1];
    round_side(&cells.upper[2 * c], a, b, true);
    round_side(&cells.lower[2 * c], a, b, false);
  }
}

}  // namespace pullbounds::cells
