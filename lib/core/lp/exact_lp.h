#pragma once
// An exact linear program (CGAL's solver over Gmpzf, exact arithmetic on the
// doubles given): the yardstick LP for the reference paths. Implemented in
// reference_solver.cpp so that CGAL's LP templates are instantiated in one
// translation unit (each costs ~30 s of build).
//
//   minimise cost . x  s.t.  row_i . x (=, <=, >=) b_i,  0 <= x <= upper
//   (upper empty: no upper bounds; an entry +inf: none on that column).
// Thread-safe: no shared state.

#include <optional>
#include <vector>

namespace pullbounds::solve {

struct ExactLp {
  enum class Relation { Equal, LessEqual, GreaterEqual };
  struct Entry {
    int column;
    double value;
  };
  struct Row {
    std::vector<Entry> entries;
    Relation relation = Relation::Equal;
    double rhs = 0.0;
  };
  int columns = 0;
  std::vector<double> cost;  // size columns
  std::vector<double> upper;  // empty, or size columns
  std::vector<Row> rows;
};

// The optimal objective; nullopt when infeasible (or unbounded).
std::optional<double> solve_exact_lp(const ExactLp& lp);

}  // namespace pullbounds::solve
