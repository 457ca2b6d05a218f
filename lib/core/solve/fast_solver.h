#pragma once
// The fast bound solver (docs/theory.md §4). Each end of Omega is the unique root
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
// Where each search starts (only speed depends on it; every bracket end is
// established by an evaluation of this set, see Termination):
// - a solver that has solved this end before starts at the root extrapolated
//   linearly in rho from its last two solves (sweeps and online curves walk
//   rho in small steps: the first iterate is then within O(drho^2) of the
//   root, and its LP basis is the last root's);
// - a fresh end of a set with at least coarse_min_points points first solves
//   the same problem on every coarse_stride-th point (caps scaled so that the
//   total capacity is the same) to coarse_tolerance, and starts the fine
//   search at that root from that optimal basis (the coarse columns are fine
//   columns, so the basis is a valid one; its duals are near the fine ones,
//   which is what the dual simplex needs). On make bench's ~600 points this
//   about halves a cold solve of either class.
// - Newton steps never cross a COR breakpoint (RootSearch::jumps), where m
//   jumps: a root at a jump takes two evaluations, not a bisection.
// The evaluations at COR breakpoints (the scan below) use an LP of their own,
// so that each end's LP stays warm at its root.
//
// COR pieces: the COR-inside rule makes m_min and m_max monotone only between
// the omegas where the COR crosses the region boundary (cor_breakpoints.h);
// after the first root, the pieces beyond it are scanned from the far end
// (one evaluation each) so that each end is the outermost root. A scan needs
// only F's sign, and most scans find the sign that moves the scan on (no
// root in that piece): weak duality (weak_dual_bound.h) with the duals of an
// earlier scan of the end (one rho step ago, or the coarse level's at nearly
// the same omega) or of its root LP proves that sign in one pass, and the LP
// is solved only when it does not (measured on make bench's ~600 points:
// every scan of the 8 rho certified, a cold fraction pair 12% cheaper on
// average). The decision is the one the LP would take, so the bounds are
// unchanged (SolverProperties.ScanCertificatesTakeTheDecisionsTheLpWouldTake).
//
// Outermost, proven: the scan above finds the outermost root only where m is
// monotone on each piece, which the COR columns break wherever the COR is
// inside (their position and moments move with omega). So each end is then
// handed to the covering of omega_cover.h, which proves that no omega between
// it and the bracket end is feasible, moving the end outwards where it finds
// one that is (FastOptions::cover).
//
// Termination: the bracket [a, b] (F(a) >= 0 >= F(b), both established by an
// evaluation or analytically at omega = 0) is narrower than `tolerance`;
// Newton steps shorter than the tolerance are lengthened by a quarter
// tolerance so that the root is straddled. The returned ends are the outer
// (infeasible) sides of their brackets, so [omega_lo, omega_hi] contains the
// true interval and is wider by at most `tolerance` at each end.
//
// Not thread-safe: give each thread its own FastSolver. Results depend on the
// warm-start history only within the tolerance (where a search starts and
// the LP's choice among tied optimal bases); sweeps and online bounds give
// every task, or fixed chunk of rho, its own FastSolver, so they are
// bit-reproducible at any thread count.

#include "pullbounds/bound_side.h"
#include "mechanics/support_set.h"
#include "solve/bound_result.h"
#include "solve/frame_problem.h"
#include "solve/omega_cover.h"
#include "lp/three_row_simplex.h"

#include <cmath>
#include <string>
#include <vector>

namespace pullbounds::solve {

struct FastOptions {
  double tolerance = 1e-10;  // absolute, rad/m, on each end
  int max_evaluations = 200; // per end; exceeding it is a Failed result
  int max_bracket_expansions = 40;
  // Coarse start (see above): every coarse_stride-th support point, at
  // coarse_tolerance (relative to the bisector bracket), seeds each end's
  // search when the set has at least coarse_min_points points; 0 = off.
  int coarse_stride = 8;
  int coarse_min_points = 256;
  double coarse_tolerance = 1e-3;
  // Settle a COR-piece scan by weak duality when the duals of an earlier
  // scan prove its sign (see weak_dual_bound.h); the result is the same
  // either way, only the cost differs (false: every scan solves its LP).
  bool scan_certificates = true;
  // Prove each end outermost by the omega covering (omega_cover.h): false
  // gives the monotone searches' ends alone, which can miss feasible pieces
  // where the COR carries mass (for tests and benches of that gap).
  bool cover = true;
  int cover_max_lps = 20000;  // per end; beyond it the end is the bracket end (BoundResult::proven = false)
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
    // The evaluations at COR breakpoints (solve_end's scan) have an LP of
    // their own: they lie far from the root, and the root search's LP stays
    // warm at the root for the next solve.
    ThreeRowSimplex scan_lp;
    // The first iterate of the next root search (unscaled rad/m; NaN: the
    // bracket's midpoint), and this end's last two solves (rho, root).
    double guess = NAN;
    double rho_seen[2] = {0.0, 0.0}, root_seen[2] = {0.0, 0.0};
    int seen = 0;
    // The root at `rho` extrapolated linearly from the last two solves (the
    // last root after one solve; NaN before any).
    double predict(double rho) const;
    void record(double rho, double root);
  };
  using Which = pullbounds::BoundSide;  // pullbounds/bound_side.h
  // One discretisation the searches run on: the set's points (fine_) or
  // every coarse_stride-th of them (coarse_), with the LP columns of both
  // ends; columns n and n + 1 are the two COR points.
  struct Level {
    End lower, upper;
    std::vector<double> x, y, cap, cost, dcost;
    void resize(size_t columns);
    // The LP columns of fp's points and the two COR columns (as loaded).
    ThreeRowSimplex::Columns columns(const FrameProblem& fp) const;
    End& end(Which which) { return which == Which::Lower ? lower : upper; }
    const End& end(Which which) const { return which == Which::Lower ? lower : upper; }
  };
  struct Eval {
    bool ok;
    bool infeasible;
    double value;       // scaled moment m(omega)
    double derivative;  // d m / d omega_scaled
  };
  Eval evaluate(Level& level, Which which, const FrameProblem& fp, double omega_scaled, bool scan = false);
  // evaluate in two steps: the costs (and the COR columns) at omega_scaled
  // into the level's arrays, returning d x_r / d omega_scaled (0 while the
  // COR is outside); then the LP on them.
  double load_costs(Level& level, Which which, const FrameProblem& fp, double omega_scaled);
  Eval solve_loaded(Level& level, Which which, const FrameProblem& fp, double dxr, bool scan);
  // Whether the duals of an earlier scan of this end (this level's, then the
  // coarse level's) or of its root LP prove min sign g > 0 on the loaded
  // costs; `value` is then a bound on F with that sign.
  bool scan_sign_proven(const Level& level, Which which, const FrameProblem& fp, double& value) const;
  // Root of F in [a, b] (scaled omega; F(a) >= 0 >= F(b) known where flagged);
  // returns the outer end of the final bracket or sets `failure`.
  double find_root(Level& level, Which which, const FrameProblem& fp, double tolerance,
                   const std::vector<double>& jumps, double a, double b, bool a_known, bool b_known,
                   int& evaluations, BoundStatus& failure, std::string& message);
  // The outermost root over the COR pieces of the bisector bracket.
  double solve_end(Level& level, Which which, const FrameProblem& fp, double tolerance, int& evaluations,
                   int& certified, BoundStatus& failure, std::string& message);
  // The coarse level's roots and optimal bases as the fine ends' starts.
  void seed_from_coarse(const FrameProblem& fp, double rho, int& evaluations, int& certified);

  FastOptions options_;
  Level fine_, coarse_;
  OmegaCover cover_;
};

}  // namespace pullbounds::solve
