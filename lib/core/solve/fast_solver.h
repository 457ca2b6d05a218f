#pragma once
// The fast bound solver (SPEC section 4). Each end of Omega is the unique root
// of a non-increasing function of omega:
//
//   m_min(omega) = min_{p in K} sum_i p_i g_i(omega)   -> root omega_lo
//   m_max(omega) = max_{p in K} sum_i p_i g_i(omega)   -> root omega_hi
//
// found by safeguarded Newton inside the bisector bracket [min(0,w), max(0,w)],
// w = -2 c_x / |c|^2. The derivative comes free from the optimal p* by the
// envelope theorem: m'(omega) = sum p*_i dg_i/domega (plus the moving-column
// term of the two COR points). Each evaluation is one ThreeRowSimplex solve,
// warm-started from the previous evaluation of the same end.
//
// COR pieces: the COR-inside rule makes m_min and m_max monotone only between
// the omegas where the COR crosses the region boundary (cor_breakpoints.h);
// after the first root, the pieces beyond it are scanned from the far end
// (one evaluation each) so that each end is the outermost root.
//
// Termination: the bracket [a, b] (F(a) >= 0 >= F(b), both established by an
// evaluation or analytically at omega = 0) is narrower than `tolerance`;
// Newton steps shorter than the tolerance are lengthened by a quarter
// tolerance so that the root is straddled. The returned ends are the outer
// (infeasible) sides of their brackets, so [omega_lo, omega_hi] contains the
// true interval and is wider by at most `tolerance` at each end.
//
// Not thread-safe: give each thread its own FastSolver. Results do not depend
// on the warm-start history beyond the LP's choice among tied optimal bases
// (sweeps and online bounds give every task, or fixed chunk of rho, its own
// FastSolver, so they are bit-reproducible at any thread count).

#include "mechanics/support_set.h"
#include "solve/bound_result.h"
#include "solve/frame_problem.h"
#include "solve/three_row_simplex.h"

#include <string>
#include <vector>

namespace pullbounds::solve {

struct FastOptions {
  double tolerance = 1e-10;  // absolute, rad/m, on each end
  int max_evaluations = 200; // per end; exceeding it is a Failed result
  int max_bracket_expansions = 40;
  // Every broken rule as "FastOptions::field = value: rule" (empty: valid);
  // the FastSolver constructor throws std::invalid_argument with all of them.
  std::vector<std::string> validate() const;
};

class FastSolver {
 public:
  explicit FastSolver(const FastOptions& options = {});
  BoundResult solve(const mechanics::SupportSet& set, double rho);

 private:
  struct End {
    ThreeRowSimplex lp;
    double last_root = 0.0;  // unscaled rad/m
    bool has_root = false;
  };
  enum class Which { Lower, Upper };
  struct Eval {
    bool ok;
    bool infeasible;
    double value;       // scaled moment m(omega)
    double derivative;  // d m / d omega_scaled
  };
  Eval evaluate(End& end, Which which, const FrameProblem& fp, double omega_scaled);
  // Root of F in [a, b] (scaled omega; F(a) >= 0 >= F(b) known where flagged);
  // returns the outer end of the final bracket or sets `failure`.
  double find_root(End& end, Which which, const FrameProblem& fp, double a, double b, bool a_known,
                   bool b_known, int& evaluations, BoundStatus& failure, std::string& message);
  // The outermost root over the COR pieces of the bisector bracket.
  double solve_end(End& end, Which which, const FrameProblem& fp, int& evaluations,
                   BoundStatus& failure, std::string& message);

  FastOptions options_;
  End lower_, upper_;
  std::vector<double> x_, y_, cap_, cost_, dcost_;
};

}  // namespace pullbounds::solve
