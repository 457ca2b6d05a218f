#include "cells/float_certificates.h"

#include "pullbounds/angles.h"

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
  const double pi = kPi;  // the double below pi: sin > 0 there
  const bool sin_nonneg = a >= 0.0 && b <= pi;
  const bool sin_nonpos = a >= -pi && b <= 0.0;
  // Rounding k1 in direction `dir` moves k1 s outward when s has that sign.
  double k0 = k[0], k1 = k[1];
  if (sin_nonneg || sin_nonpos) {
    const bool raise_k1 = up == sin_nonneg;  // upper & s >= 0, or lower & s <= 0
    k1 = raise_k1 ? float_up(k1) : float_down(k1);
  } else {
    const double nearest = static_cast<double>(static_cast<float>(k1));
    const double moved = std::abs(k1 - nearest);  // exact (Sterbenz)
    k1 = nearest;
    k0 = up ? std::nextafter(k0 + moved, kInf) : std::nextafter(k0 - moved, -kInf);
    if (moved == 0.0) k0 = k[0];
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
