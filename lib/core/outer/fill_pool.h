#pragma once
// The fill pools of the outer solver's Dantzig-Wolfe master (outer_solver.h,
// 3). A knapsack fill (capped classes) is an extreme point of {w >= 0, sum w
// = 1, group rows}. Those rows depend on the columns' caps and groups only
// (the positions give the fill's CoP, the values its value: both
// recomputed where a fill is used), so a fill stays a feasible point of
// every evaluation that builds columns with the same caps and groups, and
// carry() maps it onto others. Each end problem keeps its last master's
// fills for the next evaluation; they only start the master (its value is
// one they attain; every certificate still comes from a knapsack).
//
// One FillPool per side (upper, lower) holds the fills of its two end
// problems (ends a and b of the rho cell) and the column layout they refer
// to. Not thread-safe; owned by one OuterSolver. Deterministic.

#include "outer/outer_column.h"

#include <cstddef>
#include <utility>
#include <vector>

namespace pullbounds::solve {

struct Fill {
  std::vector<std::pair<int, double>> weights;  // (column, weight) entries; w_k sums column k's
};

// One entry per column (price() records each piece's two ends; most
// cancel), in the order the columns were first met; `dense` is scratch of
// at least `columns` zeros, left all zero.
void compact(Fill& f, size_t columns, std::vector<double>& dense);

class FillPool {
 public:
  std::vector<Fill>& fills(int end) { return fills_[end]; }  // 0: end a, 1: end b
  void clear() {
    fills_[0].clear();
    fills_[1].clear();
  }
  // The pools onto a new build (its leaves, in column order and grouped per
  // region cell, `columns` columns, `cells` region cells): a cell whose
  // leaves have the same shapes as before keeps its weights; in a cell
  // refined otherwise a fill's mass there is spread over the new leaves in
  // proportion to their caps (a fill with mass in a cell that has no leaves
  // now is dropped). Then the layout is the new one's.
  void carry(const std::vector<LeafLayout>& leaves, size_t columns, size_t cells);

 private:
  std::vector<Fill> fills_[2];
  std::vector<LeafLayout> layout_;  // the leaves of the columns the fills refer to
  size_t known_columns_ = 0;
  std::vector<int> carry_map_, old_begin_, new_begin_;
  std::vector<double> carry_mass_;
  struct Share {
    int column;
    double share;  // of the cell's carried mass
  };
  std::vector<Share> spread_;      // carry(): the changed cells' shares
  std::vector<int> spread_begin_;  // cell i's shares: spread_[spread_begin_[i], spread_begin_[i + 1])
};

}  // namespace pullbounds::solve
