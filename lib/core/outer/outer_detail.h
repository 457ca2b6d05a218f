#pragma once
// Constants and small helpers shared by the outer solver's files
// (outer_solver, outer_relaxation, knapsack_pricer, fill_pool, outer_master); internal to
// lib/core/outer.

#include "outer/outer_solver.h"
#include "geometry/outward_rounding.h"
#include "geometry/polygon.h"
#include "outer/cell_moment.h"
#include "mechanics/moment_curvature.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pullbounds::solve::outer_detail {

// Area of a leaf polygon, rounded up (a cap may only grow).
inline double polygon_area(const std::vector<mechanics::Vec2>& ring) {
  return geometry::up(std::abs(geometry::signed_area(geometry::Polygon{ring})), geometry::kSums);
}

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kHalfSqrt2 = 0.70710678118654757;  // rounded up
// Round-off allowance (scaled units, moments are O(1)): added to every
// first-order remainder and, times (1 + |lambda|_1), to every certificate.
inline constexpr double kOuterRoundoff = 1e-12;
// Dantzig-Wolfe stops when certificate - master value <= this (scaled
// moment, ~1e-9 of the object's size): the certificate stays valid, it is
// only that much above the relaxation's optimum (~1e-7 rad/m at the root).
inline constexpr double kFillGap = 1e-9;
// The knapsack's band (price()): every kPieceSample-th piece estimates the
// slopes where the taken mass passes kBandLow and kBandHigh (the fill needs
// mass 1); the pieces between are selected, the steeper taken whole.
inline constexpr size_t kPieceSample = 16;
inline constexpr double kBandLow = 0.8;
inline constexpr double kBandHigh = 1.25;
// The threshold memory's smallest band (KnapsackPricer::Threshold), relative
// to 1 + |sigma| (scaled moments are O(1); acrylic bench contact, fraction
// 0.25: 96% of the prices' splits fall inside it).
inline constexpr double kBandFloor = 3e-3;
// Guided refinement (outer_solver.h, 4): a leaf is hot when one of its
// columns is within this (relative) of the certificate's maximum; at most
// this many rounds of splitting per evaluation (each one certificate).
inline constexpr double kHotMargin = 1e-9;
inline constexpr int kMaxGuidedRounds = 64;
// Leaves with d_min > kFarLeaf (hd + r w) (distance to the COR over the rho
// cell against the leaf's circumradius plus its sweep) take the first-order
// form without computing the zeroth-order bound (outer_solver.h, 2). Acrylic
// bench contact: every cell as tight or tighter (by 0.009 rad/m in the mean,
// exact; 0.013, fraction 0.25); at 2 instead of 8 exact cells were up to 1.9
// rad/m looser, at 16 nothing changed.
inline constexpr double kFarLeaf = 8.0;
// Root searches (outer_solver.h, 5): an expansion step follows the secant of
// its last two values for at most this many times the step before (4x, as
// the plain expansion, made the searches that started 100+ tolerances from
// a root creep; acrylic bench contact, exact: 2,389 -> 2,314 evaluations).
inline constexpr double kSecantGrowth = 16.0;
// The next expansion step after a step of length `taken` moved the
// certificate from f0 to f1 (same sign): 4x, or, where the values approach
// zero, the secant's distance to it plus 0.45 tol (at least 0.9 tol, at most
// kSecantGrowth x): just past the predicted root.
inline double expansion_step(double taken, double f0, double f1, double tol) {
  const double a0 = std::abs(f0), a1 = std::abs(f1);
  if (!(std::isfinite(a0) && std::isfinite(a1) && a1 < a0)) return 4.0 * taken;
  return std::clamp(a1 * taken / (a0 - a1) + 0.45 * tol, 0.9 * tol, kSecantGrowth * taken);
}
// Column generation (uncapped): after the first round the restricted LP
// holds the best column of this many groups under the current multipliers,
// plus the groups of the last solution (end_certificate).
inline constexpr size_t kRestrictedGroups = 48;
// Fills an end problem keeps for the next evaluation (capped_certificate).
inline constexpr size_t kPoolFills = 16;
// Far-field error of a unit-distance cell (4 above): H(1, 1) / 4 and M2(1, 1) / 8.
inline constexpr double kFarSpatial = (2.0 + mechanics::kTwoOverSqrt3) / 4.0;
inline constexpr double kFarRho = (1.0 + 3.0 + mechanics::kTwoOverSqrt3) / 8.0;
// Sine cells (6 in the header): an evaluation is valid when every leaf has
// 1 + 2 a_min >= this (the bound of I stays finite and the COR stays off the
// leaf along the whole path 0 -> omega); |nu| S r_max <= 0.45 guarantees it.
inline constexpr double kSineMinQ = 0.1;
inline constexpr double kSineSafeSpeed = 0.45;
// int_0^1 (1 + t e)^(-3/2) dt = 2 / (p (p + 1)), p = sqrt(1 + e), e > -1: the
// bound of I in 6 of the header (upper with e = 2 a_min, as |v|^2 >= 1 + 2 t
// omega x1; lower with e = 2 a_max + b_max, as |v|^2 <= 1 + t (2 omega x1 +
// omega^2 r^2) for t in [0, 1]).
inline double sine_integral(double e) {
  const double p = std::sqrt(1.0 + e);
  return 2.0 / (p * (p + 1.0));
}

using mechanics::arc_box_ends;  // mechanics/moment_curvature.h
using mechanics::norm_up;

// Illinois regula falsi between u (unproven) and p (proven) until they are
// within tol or `budget` more evaluations are spent; returns the proven side.
// Each trial is the interpolated root moved 0.45 tol towards the end that is
// farther from it: once the interpolation is accurate, one trial replaces
// each end and the bracket is below tol after two evaluations (plain regula
// falsi keeps one end fixed and needs several more to close it).
template <class F>
inline double illinois(F& f, double u, double fu, double p, double fp, double tol, int budget, double* slope = nullptr) {
  int side = 0;
  double raw_u = fu, raw_p = fp;  // fu, fp without the Illinois halvings
  for (int used = 0; std::abs(p - u) > tol && used < budget; ++used) {
    double m = 0.5 * (u + p);
    if (std::isfinite(fu) && std::isfinite(fp) && fu > fp) {
      const double t = fu / (fu - fp);
      m = u + std::clamp(t, 0.0, 1.0) * (p - u);
    }
    {
      const double shift = 0.45 * tol * (std::abs(m - u) > std::abs(p - m) ? -1.0 : 1.0) * (p > u ? 1.0 : -1.0);
      // Inside the bracket by 2% of it (guaranteed shrinkage) or, when the
      // bracket is small, a quarter tolerance.
      const double lo = std::min(u, p), hi = std::max(u, p), inset = std::min(0.02 * (hi - lo), 0.25 * tol);
      m = std::clamp(m + shift, lo + inset, hi - inset);
    }
    const double fm = f(m);
    if (fm < 0.0) {
      p = m;
      fp = raw_p = fm;
      if (side == 1) fu *= 0.5;
      side = 1;
    } else {
      u = m;
      fu = raw_u = std::isfinite(fm) ? fm : std::numeric_limits<double>::quiet_NaN();
      if (side == -1) fp *= 0.5;
      side = -1;
    }
  }
  if (slope && std::isfinite(raw_u) && std::isfinite(raw_p) && raw_u > raw_p && p != u) *slope = (raw_p - raw_u) / (p - u);
  return p;
}

}  // namespace pullbounds::solve::outer_detail
