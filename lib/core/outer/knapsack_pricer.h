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
// set_columns() once per build of the columns, set_values() once per value
// vector (capped), then price() per multiplier. Not thread-safe; owned by
// one OuterSolver. Deterministic.

#include "outer/outer_column.h"

#include <cstddef>
#include <utility>
#include <vector>

namespace pullbounds::solve {

class KnapsackPricer {
 public:
  // Orders the columns (groups contiguous) for pricing: by increasing cap,
  // then index, within each group (capped: the envelope's order).
  void set_columns(const std::vector<OuterColumn>& columns, bool capped);
  // The values v (one per column) in pricing order; capped classes, before price().
  void set_values(const std::vector<double>& v);
  // lambda . c + K(lambda) plus its round-off allowance (scaled units), for
  // the columns given to set_columns(); +inf if the caps cannot reach mass 1
  // (they always can: they sum to 1 / f >= 1). `v`: the values (uncapped).
  double price(const std::vector<OuterColumn>& columns, const std::vector<double>& v, double lx, double ly,
               double copx, double copy);
  // Uncapped: each group's best column at the last price().
  const std::vector<int>& chosen() const { return chosen_; }
  // Capped: the last fill's CoP and value (scaled).
  double solution_x() const { return solution_x_; }
  double solution_y() const { return solution_y_; }
  double solution_value() const { return solution_value_; }
  // While set, price() appends the fill's weights (column, weight; a column
  // may repeat: readers sum) to *out.
  void record_into(std::vector<std::pair<int, double>>* out) { record_ = out; }
  int prices() const { return prices_; }  // price() calls so far

 private:
  double price_uncapped(const std::vector<double>& v, double lx, double ly);
  void build_pieces(const std::vector<OuterColumn>& columns, double lx, double ly);
  double fill_pieces(const std::vector<OuterColumn>& columns, const std::vector<double>& v);

  bool capped_ = false;
  // Each group's end in mass_order_, and the columns' x, y, cap and value in
  // that order (price() reads them contiguously).
  std::vector<int> mass_order_, group_end_;
  std::vector<double> mo_x_, mo_y_, mo_cap_, mo_v_;
  std::vector<int> chosen_;
  struct HullPoint {
    double mass, value;
    int column;  // -1: the origin
  };
  struct Piece {
    double slope, length;
    int group, order, from, to;  // from/to: columns (-1: the origin)
  };
  struct SlopeLength {
    double slope, length;
  };
  std::vector<HullPoint> hull_pts_, chain_;
  std::vector<Piece> pieces_, band_;
  std::vector<SlopeLength> sample_;
  double solution_x_ = 0, solution_y_ = 0, solution_value_ = 0;
  std::vector<std::pair<int, double>>* record_ = nullptr;
  int prices_ = 0;
};

}  // namespace pullbounds::solve
