#pragma once
// A slow, independent yardstick for the point problem with the COR columns
// (docs/theory.md §3): the extreme moment at one omega by CGAL's exact LP
// (exact arithmetic on the doubles given), with the moments, the contact
// frame's points and the COR-inside rule written here from the definitions,
// not taken from the solvers. Used by the break-it tests of the covering
// proof (omega_cover_test.cpp) and of the certified cells.

#include "mechanics/support_set.h"

#include <optional>
#include <vector>

namespace pullbounds::testing {

class CorOracle {
 public:
  CorOracle(const mechanics::SupportSet& set, double rho);
  // min (maximise = false) or max over the class of sum_i p_i g_i(omega),
  // plus the two COR columns (moments -|x_r|, +|x_r|, cap U) while the COR
  // (x_r, 0), x_r = -1/omega, is inside the COR region; nullopt when the
  // class is empty. Units: metres (moment per unit normal force). The CoP
  // rows hold to 1e-13 of the object's reach (see the .cpp).
  std::optional<double> extreme(double omega, bool maximise) const;
  // The COR on the region's boundary counts as inside (the closed region, as
  // in the solvers' model) by default; false: the open interior only.
  void set_closed(bool closed) { closed_ = closed; }
  // The bisector bracket [min(0, w), max(0, w)], w = -2 c_x / |c|^2 (rad/m).
  double bracket_lo() const { return std::min(0.0, wend_); }
  double bracket_hi() const { return std::max(0.0, wend_); }
  double cop_x() const { return cx_; }

 private:
  const mechanics::SupportSet& set_;
  mechanics::ContactFrame frame_;
  std::vector<double> x1_, x2_;
  double cx_ = 0.0, cy_ = 0.0, wend_ = 0.0;
  bool closed_ = true;
};

}  // namespace pullbounds::testing
