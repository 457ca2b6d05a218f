#pragma once
// One (support set, rho) in the contact frame: the data every solver works on.
//
// Points are stored scaled by 1/L (L = largest |x_i| in the frame), so the
// LP rows (1, x1, x2) are O(1); omega scales by L and moments by 1/L
// (g is homogeneous: g(x/L; omega L) = g(x; omega) / L). `scale` = L.

#include "mechanics/support_set.h"

#include <vector>

namespace pullbounds::solve {

// The COR within this share of the object's reach of the outline counts as on it.
inline constexpr double kCorBoundaryShare = 1e-12;

struct FrameProblem {
  std::vector<double> x1, x2;  // scaled contact-frame support points
  double cop_x1 = 0, cop_x2 = 0;  // scaled contact-frame CoP
  double scale = 1.0;          // L, metres
  double mass_cap;             // U (inf = none)
  const mechanics::SupportSet* set = nullptr;
  mechanics::ContactFrame frame;

  int size() const { return static_cast<int>(x1.size()); }
  // The bisector bracket of docs/theory.md §4 in unscaled omega: [min(0,w), max(0,w)],
  // w = -2 c_x / |c|^2.
  double bracket_end() const;
  // Whether the rotation centre for (unscaled) omega lies in the closed COR
  // region: inside, or on its boundary (within kCorBoundaryShare * scale).
  // Where the contact frame's x-axis runs along an outline edge (a contact on
  // that edge, rho where the pull is perpendicular to it) the COR travels on
  // the boundary for a whole range of omega: with the open interior the COR
  // columns were dropped there and omega_hi of the MIT square at a corner
  // contact, rho = -pi/4, came out 23.23 rad/m where the closed region's is
  // 24.45 (the continuous object's outer bound: 24.47).
  bool cor_inside(double omega) const;
};

FrameProblem make_frame_problem(const mechanics::SupportSet& set, double rho);

// The point LP's two COR columns (docs/theory.md §3) at columns n = fp.size()
// and n + 1 of the arrays, for scaled omega w, in min form with `sign` (+1:
// m_min, -1: m_max): position (x_r, 0), costs sign (-+|x_r|), cap U and the
// cost derivatives; all zero (cap 0) while the COR is outside. Returns
// d x_r / d w (0 while outside), for the envelope derivative's term of the
// moving columns. Shared by FastSolver and the covering's evaluations, so that
// both pose the same problem.
double load_cor_columns(const FrameProblem& fp, double w, double sign, double* x, double* y, double* cap,
                        double* cost, double* dcost);

}  // namespace pullbounds::solve
