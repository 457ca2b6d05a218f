#pragma once
// The outer solver's pricer (outer_solver.h, 3): for CoP multipliers lambda,
//   lambda . c + K(lambda),  K = max { sum_k w_k a_k : w >= 0, sum w = 1, group rows },
//   a_k = v_k - lambda . y_k,
// the certificate of weak duality. Uncapped classes: K = max_k a_k, and the
// best column of each group is kept (column generation reads it). Capped
// classes (the fraction class): per group the upper concave envelope of
// (0, 0) and the points (u_k, u_k a_k), whose pieces are taken by decreasing
// slope until the mass is 1 (a weighted selection over a band of slopes
// estimated from a sample: expected O(n)); the fill's CoP and value are
// kept, and its weights are recorded when asked.
//
// Pinned squares in closed form. A pinned square (outer_solver.h, 2) of
// side s, cap Q, has its sites at the body offsets (+-s/2, +-s/2) (cap Q/4),
// (+-s/6, +-s/6) (cap 3Q/4) and 0 (cap Q). Where its values are affine in
// the site, v(y) = v_c + b . (y - c) (first-order leaves; zeroth-order:
// b = 0), a_k = A + p . delta_k with A = v_c - lambda . c and p the body-axis
// slope of v - lambda . y times s/2, delta_k in {+-1, +-1/3, 0}^2. The best
// site of each cap then lies in the quadrant of sign(p), with a = A + t,
// A + t/3 and A, t = |p_1| + |p_2|, and the envelope of (0, 0), (Q/4,
// Q/4 (A + t)), (3Q/4, 3Q/4 (A + t/3)), (Q, Q A) is three pieces of slopes
// A + t, A, A - t and lengths Q/4, Q/2, Q/4 (one piece of slope A over Q
// when t = 0): no hull to build. v_c, p's value part (half the difference of
// two corners' values) and the positions' part (half the difference of two
// corners' positions) are read off the columns, so the closed form prices
// the columns it is given, up to rounding (~1e-16 of the values, inside the
// certificate's allowance).
//
// Threshold memory (capped). The fill splits at the slope sigma* where the
// taken mass reaches 1; successive prices of one end problem (new
// multipliers, a nearby omega) split close to each other. With a memory,
// price() first takes every piece steeper than sigma + band whole and
// selects only the pieces within [sigma - band, sigma + band]; the pinned
// squares' pieces are then never stored, and a square wholly above the band
// is taken as its centre at its cap (its three pieces' sum). Where the band
// does not hold the split (the steeper mass reaches 1, or the band's does
// not), it is widened 8x once, then the fill starts from scratch: the fill
// is the knapsack's either way, up to summation order. The next band is four
// times the split's last move, at least kBandFloor (1 + |sigma|).
//
// set_columns() once per build of the columns, set_values() once per value
// vector (capped), then price() per multiplier. Not thread-safe; owned by
// one OuterSolver. Deterministic.

#include "outer/outer_column.h"

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace pullbounds::solve {

class KnapsackPricer {
 public:
  // Orders the columns (groups contiguous) for pricing: by increasing cap,
  // then index, within each group (capped: the envelope's order).
  // affine_pinned (capped; per group, may be empty): the group is a pinned
  // square whose values are affine in the site (OuterRelaxation::affine_pinned),
  // priced in closed form (below).
  void set_columns(const std::vector<OuterColumn>& columns, bool capped,
                   const std::vector<char>& affine_pinned = {});
  // The values v (one per column) in pricing order; capped classes, before price().
  void set_values(const std::vector<double>& v);
  // lambda . c + K(lambda) plus its round-off allowance (scaled units), for
  // the columns given to set_columns(); +inf if the caps cannot reach mass 1
  // (they always can: they sum to 1 / f >= 1). `v`: the values (uncapped).
  double price(const std::vector<OuterColumn>& columns, const std::vector<double>& v, double lx, double ly,
               double copx, double copy);
  // Uncapped: each group's best column at the last price(), its a_k, and
  // where each group's columns end.
  const std::vector<int>& chosen() const { return chosen_; }
  const std::vector<double>& group_best() const { return group_best_; }
  const std::vector<int>& group_ends() const { return group_end_; }
  // Capped: the last fill's CoP and value (scaled).
  double solution_x() const { return solution_x_; }
  double solution_y() const { return solution_y_; }
  double solution_value() const { return solution_value_; }
  // While set, price() appends the fill's weights (column, weight; a column
  // may repeat: readers sum) to *out.
  void record_into(std::vector<std::pair<int, double>>* out) { record_ = out; }
  int prices() const { return prices_; }  // price() calls so far
  // Capped: where one problem's last fill split (the slope sigma of its
  // last piece taken) and the band around it that the next price of that
  // problem tries first. The caller owns it, one per problem (e.g. end and
  // form); NaN: none yet. It changes only the work, never the fill.
  struct Threshold {
    double sigma = std::numeric_limits<double>::quiet_NaN();
    double band = 0.0;
  };
  // While set, price() starts from *memory and updates it.
  void remember_threshold_in(Threshold* memory) { threshold_ = memory; }

 private:
  struct Piece {
    double slope, length;
    int group, order, from, to;  // from/to: columns (-1: the origin)
  };
  struct PinnedSquare;
  double price_uncapped(const std::vector<double>& v, double lx, double ly);
  // The hull pieces of every group that is not a pinned square, and with
  // pinned_too those of the pinned squares too (closed form).
  void build_pieces(const std::vector<OuterColumn>& columns, double lx, double ly, bool pinned_too);
  // A pinned square at multipliers lambda: A, the slope's two body-axis
  // parts p1, p2 (times s/2) and t = |p1| + |p2| (the closed form above).
  struct SquareSlopes {
    double a, p1, p2, t;
  };
  static SquareSlopes square_slopes(const PinnedSquare& sq, double lx, double ly);
  // Its pieces (3, or 1 when t = 0) into out; their count.
  static int square_pieces(const PinnedSquare& sq, const SquareSlopes& s, Piece* out);
  static bool by_slope(const Piece& p, const Piece& q);  // decreasing slope, then group, then order
  // The fill (.cpp): from scratch over pieces_, or over a band of slopes.
  void fill_pieces();
  bool fill_band(double lx, double ly, double top, double bottom, bool pinned_implicit);
  void select_and_take(std::vector<Piece>& list, size_t lo, size_t hi);
  void take_piece(const Piece& p, double take);
  void take_square(const PinnedSquare& sq, double a);
  void reset_fill();

  bool capped_ = false;
  // Per group: its index in pinned_ (-1: priced as a hull). Per pinned
  // square: its centre c, half the corner differences e1 = (y_1 - y_0) / 2,
  // e2 = (y_2 - y_0) / 2 (frame a), and from set_values() v_c, d1 = (v_1 -
  // v_0) / 2, d2 = (v_2 - v_0) / 2 (sites in make_sites' order: corners 0-3
  // with bit 0 the sign of the first body offset, bit 1 of the second), its
  // cap Q, group and first column (price() reads only these).
  std::vector<int> pinned_of_group_;
  struct PinnedSquare {
    double cx, cy, e1x, e1y, e2x, e2y, vc, d1, d2, cap;
    int group, first;  // its group and first column
  };
  std::vector<PinnedSquare> pinned_;
  // Each group's end in mass_order_, and the columns' x, y, cap and value in
  // that order (price() reads them contiguously).
  std::vector<int> mass_order_, group_end_;
  std::vector<double> mo_x_, mo_y_, mo_cap_, mo_v_;
  std::vector<int> chosen_;
  std::vector<double> group_best_;
  struct HullPoint {
    double mass, value;
    int column;  // -1: the origin
  };
  struct SlopeLength {
    double slope, length;
  };
  std::vector<HullPoint> hull_pts_, chain_;
  std::vector<Piece> pieces_, band_;
  std::vector<SlopeLength> sample_;
  double solution_x_ = 0, solution_y_ = 0, solution_value_ = 0;
  // The fill in progress: its mass, its sum K, the last piece's slope, and
  // the columns and values it is taken over.
  double fill_mass_ = 0, fill_sum_ = 0, last_slope_ = 0;
  const std::vector<OuterColumn>* fill_columns_ = nullptr;
  const std::vector<double>* fill_values_ = nullptr;
  std::vector<std::pair<int, double>>* record_ = nullptr;
  Threshold* threshold_ = nullptr;
  int prices_ = 0;
};

}  // namespace pullbounds::solve
