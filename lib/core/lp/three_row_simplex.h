#pragma once
// Bounded-variable primal simplex specialised to three equality rows:
//
//   minimise  sum_j cost_j p_j
//   subject to sum_j p_j = b0,
//              |sum_j x_j p_j - b1| <= r1,  |sum_j y_j p_j - b2| <= r2,
//              0 <= p_j <= upper_j   (upper_j may be +inf; 0 fixes p_j at 0)
//
// r1 = r2 = 0 (the default) are the equality rows of the point problems; the
// ranged form is the certified-cell relaxation of docs/theory.md §9 (a COR mass that
// moves within a cell shifts the CoP by at most r). A ranged row k carries a
// slack s_k in [0, 2 r_k] with column e_k: row_k . p + s_k = b_k + r_k.
//
// Column j is (1, x_j, y_j). A basis has three columns, so pricing and the
// ratio test cost O(n) and the 3x3 basis inverse is refreshed directly each
// pivot (no drift to accumulate).
//
// Warm start: the basis and the bound status of every column are kept between
// calls. When the columns or costs change (a new omega, a new rho) the old basis
// is re-factorised and reused if it is still primal feasible; otherwise phase 1
// starts from an artificial basis. The constraint rows do not depend on omega
// or rho in the body frame, so reuse is the rule and phase 1 the exception.
//
// Degenerate and near-singular cases, the explicit rule:
// - a pivot element must exceed kPivotTolerance (relative to the column);
//   among ratio-test ties the largest pivot wins (duplicate points give equal
//   columns: the tie rule picks one, never a singular basis);
// - after kDegenerateLimit consecutive degenerate pivots the entering and
//   leaving choices switch to Bland's smallest-index rule until a pivot makes
//   progress, which rules out cycling (CoP on the outline and collinear
//   points make such vertices);
// - a basis whose determinant falls below kSingularTolerance is dropped and
//   phase 1 restarts; rank-deficient rows (all points collinear) leave an
//   artificial basic at level 0 with its bounds fixed to [0, 0];
// - a hard iteration cap returns Status::IterationLimit, never a loop.
// Callers scale the data to O(1) (see FrameProblem).
//
// Boxed problems (every column with upper_j > 0 has a finite upper_j: the
// contact-fraction class and its ranged cell form) are solved by the DUAL
// simplex with the bound-flipping ratio test instead. Why: with caps, the
// optimum puts every column whose reduced cost d_j = c_j - pi . a_j is
// negative at its cap, hundreds of them, and a change of omega moves the costs
// of all columns at once. The primal simplex repairs that one bound flip per
// improving step; the dual simplex keeps the basis, puts every nonbasic column
// at the bound its reduced cost asks for (a boxed basis is then always dual
// feasible), and restores primal feasibility in a few pivots, each passing as
// many reduced-cost breakpoints as the dual objective's slope allows:
//
//   leaving row r with primal infeasibility delta (x_r below 0 or above u_r),
//   row alpha_j = (B^-1)_r . a_j; candidates are the columns whose move
//   reduces |delta|; sorted by |d_j / alpha_j| they are passed (flipped to
//   their other bound) while the slope |delta| - sum |alpha_j| u_j stays
//   positive, and the one where it turns is the entering column.
//
// Each dual iteration costs one vectorised O(n) pass (reduced costs and
// pivot row together, no division; then the flags, one byte per column, in a
// loop of their own: see price_columns in the .cpp), a scan of the flags and a
// selection over a few candidates: first a histogram in quarter octaves of
// every 16th column's weight, by the difference of the bit patterns of its
// ratio's numerator and pivot (a log2 to within 0.09, no division),
// estimates a ratio t at or above the one where the weights exceed 1.5 times
// the slope; the pass then flags the candidates with ratio <= t (plus a
// margin), and the scan gathers them, eight flags to a word. Every candidate
// of a smaller ratio than the kept ones is kept, so if the slope turns among
// them at a ratio <= t, that is the turn of the whole candidate set, the
// same columns passed and the same tie window; otherwise (the estimate was
// low) the selection runs again over the candidates up to 16 t, then over
// every candidate. The estimate decides only the speed and the order in
// which the passed columns' moves are summed (rounding), never which
// columns pass or enter, short of exact ties in ratio and pivot
// (ThreeRowSimplex.PartialRatioTestsAgreeWithThePrimalOnLargeGrids).
// A dual solve's setup (every nonbasic column to the bound its reduced cost
// asks for) is one vectorised pass too, and p_j of every nonbasic column is
// kept beside its status, so that the objective and solution_dot are
// branch-free dot products; the support list is built only when asked for.
//
// Cold start (no basis to reuse): a crash basis instead of the artificial
// one. With pi = (t, 0, 0), t the cost at which the cheapest columns' caps
// first reach b0 (a weighted selection), every column cheaper than t sits at
// its cap and the column at t is basic with the rest of the mass: row 0 is
// satisfied from the start and only the two moment rows are left to the
// dual pivots (measured on make bench's ~600-point fraction solves: 9.4 dual
// iterations per cold solve instead of 10.6; a warm solve needs 3.2).
// The dual path reports Infeasible only after the primal phase 1 agrees, and
// falls back to the primal simplex on its iteration cap or a singular basis,
// so the result (an optimal vertex or Infeasible) means the same either way.
// Not thread-safe: one instance per thread.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace pullbounds::solve {

namespace simplex_detail {
// Scratch storage that grows without initialising its elements (a fresh
// solver would otherwise zero tens of kilobytes it overwrites before reading
// them): resize keeps the contents only when it does not grow. Trivial T only.
template <class T>
class Scratch {
 public:
  void resize(size_t n) {
    if (n > capacity_) {
      data_.reset(new T[n]);  // default-initialised: indeterminate until written
      capacity_ = n;
    }
    size_ = n;
  }
  size_t size() const { return size_; }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  T* begin() { return data_.get(); }
  T* end() { return data_.get() + size_; }

 private:
  std::unique_ptr<T[]> data_;
  size_t size_ = 0, capacity_ = 0;
};

// One dual iteration's pivot row r of B^-1 (r0, r1, r2) and duals (p0, p1, p2).
struct PivotRow {
  double r0, r1, r2, p0, p1, p2;
  double toward;       // sign of alpha that helps a column at 0
  double pivot_floor;  // |alpha_j| at or below it: never a candidate
};
}  // namespace simplex_detail

class ThreeRowSimplex {
 public:
  enum class Status { Optimal, Infeasible, IterationLimit };
  // Automatic: dual simplex for boxed problems, primal otherwise.
  // Primal: always the primal simplex (the independent check in the tests).
  enum class Method { Automatic, Primal };

  static constexpr double kFeasibilityTolerance = 1e-9;
  static constexpr double kOptimalityTolerance = 1e-12;
  static constexpr double kPivotTolerance = 1e-9;
  static constexpr double kSingularTolerance = 1e-13;
  static constexpr int kDegenerateLimit = 20;

  struct Columns {
    const double* x;
    const double* y;
    const double* upper;
    int n;
    double range_x = 0.0;  // r1 >= 0: half-width of the x row
    double range_y = 0.0;  // r2 >= 0: half-width of the y row
    // Whether every column with upper_j > 0 has a finite upper_j (the dual
    // path's condition): Check scans the bounds on every solve; a caller that
    // knows (every cap is the class's mass cap) says Boxed or Open.
    enum class Caps : int8_t { Check, Boxed, Open } caps = Caps::Check;
  };

  // Solves with the given columns, costs (length n) and right-hand side.
  // `second` (length n, optional): a vector whose dot product with the
  // solution is wanted too (second_dot()); it is summed in the objective's
  // pass, in the same order as solution_dot would.
  Status solve(const Columns& columns, const double* cost, const Eigen::Vector3d& b,
               const double* second = nullptr);
  void set_method(Method method) { method_ = method; }

  // After Status::Optimal: the objective and the primal solution, as the list
  // of columns with p_j > 0 (basic columns and those at their upper bound).
  double objective() const { return objective_; }
  struct Entry {
    int column;
    double value;
  };
  // Built on the first call after a solve (the dual path has hundreds of
  // capped columns; callers that need only sums use solution_dot).
  const std::vector<Entry>& support() const;
  // sum_j p_j v_j over the real columns (v of length n), and one p_j.
  double solution_dot(const double* v) const;
  // After Status::Optimal: sum_j p_j second_j of solve's `second` (0 without).
  double second_dot() const { return second_dot_; }
  double value(int column) const;
  Eigen::Vector3d duals() const { return duals_; }
  int iterations() const { return iterations_; }
  // The basis of the last Optimal solve as column indices (real columns are
  // 0..n-1); false when there is none or it holds an artificial or slack.
  bool basis_columns(int out[3]) const;
  // Starts the next solve from `basis` (three real columns of the next
  // problem, which has n real columns, every other column at 0) as if it were
  // a previous solve's: a basis carried from another problem with the same
  // rows, e.g. the optimal basis of a subsample of the columns. The solve
  // checks it like any warm start (a singular or infeasible one falls back).
  void seed_basis(int n, const int basis[3]);
  bool warm_started() const { return warm_started_; }
  // Whether the last solve finished on the dual path (for tests and benches).
  bool used_dual() const { return used_dual_; }
  // The last solve's dual ratio tests, and how many of them had to select
  // over every candidate (the partial set of the histogram's threshold did
  // not hold the turn); for tests and benches.
  int ratio_tests() const { return ratio_tests_; }
  int full_ratio_tests() const { return full_ratio_tests_; }
  // ... and how many had to try the second, wider partial set (16 t).
  int wide_ratio_tests() const { return wide_ratio_tests_; }

 private:
  enum : int8_t { kLower = 0, kUpper = 1, kBasic = 2 };
  bool any_real_at_upper() const;  // a column j < n at its upper bound
  // Columns n..n+2 are the artificials (sign_k e_k, only in phase 1);
  // n+3 and n+4 the slacks of the ranged x and y rows (e_1, e_2).
  static constexpr int kExtra = 5;
  bool is_artificial(int j) const { return j >= n_ && j < n_ + 3; }
  Eigen::Vector3d column(int j) const;
  double upper(int j) const;
  bool refactor();
  void cold_start(const Eigen::Vector3d& b, bool keep_bounds);
  Status iterate(const double* cost, bool phase_one);
  // The parts of one primal iteration (three_row_simplex.cpp).
  struct PrimalStep {
    double t = 0.0;      // the step length
    int leave = -1;      // the leaving basis row; -1: a bound flip of the entering column
    bool to_upper = false;  // the leaving column goes to its upper bound
  };
  enum class PivotOutcome { Done, Singular, Fail };
  int price_entering(const double* cost, bool phase_one, const Eigen::Vector3d& pi, bool bland,
                     const std::vector<int>& excluded);
  PrimalStep primal_ratio_test(int enter, const Eigen::Vector3d& w, double sigma, bool bland) const;
  void flip_bounds_batched(const double* cost, bool phase_one, const Eigen::Vector3d& pi, int enter);
  PivotOutcome try_pivot(int enter, int row, bool to_upper);
  PivotOutcome pivot_other_row(int enter, int leave, const Eigen::Vector3d& w, double sigma);
  double cost_of(int j, const double* cost, bool phase_one) const;
  void recompute_rhs(const Eigen::Vector3d& b);
  // A nonbasic column to its other bound (0 <-> upper_j), rhs_ kept consistent.
  void flip_bound(int j);
  // Every candidates_[0, count) to its other bound (the passed breakpoints).
  void flip_passed(size_t count);
  void finish(const double* cost, const double* second);
  // sum_j p_j v_j and sum_j p_j w_j (w may be null) in one pass.
  void solution_dots(const double* v, const double* w, double& sv, double& sw) const;
  bool boxed() const;
  // The dual simplex; Optimal, or IterationLimit when the caller should fall
  // back to the primal path (also for a suspected infeasibility).
  Status solve_dual(const double* cost, const Eigen::Vector3d& b);
  // Its parts (three_row_simplex.cpp).
  void dual_start(const double* cost, const Eigen::Vector3d& b, bool warm, const Eigen::Vector3d& pi);
  int dual_leaving_row(double& delta) const;
  bool dual_ratio_test(const double* cost, int r, double delta, const Eigen::Vector3d& pi, size_t& turn, size_t& chosen);
  // Bound-flipping ratio test over candidates_[0, count): false when the
  // slope outlasts every candidate of a partial set (complete = false), or
  // when the turn's tie window may reach past `threshold` (ratios above it
  // were left out).
  bool pass_breakpoints(double slope, size_t count, bool complete, double threshold, size_t& turn, size_t& chosen,
                        double& residual);
  // The gathering limit of a threshold (a margin above it, see the .cpp).
  static double gather_limit(double threshold);
  // Candidates of one dual iteration into candidates_ (ratios divided out),
  // returns their count: those flagged in keep_ (numerator <= limit pivot)
  // and the extras with ratio <= limit, or, with `all`, every candidate.
  struct Candidate;
  size_t gather_candidates(double limit, bool all, const Candidate* extra, size_t extras);
  // The estimated turn: a bound above every ratio in the bucket where a
  // sample of the candidates' weights (every 16th real column's, computed
  // here for the pivot row, plus `extra`) first exceeds 1.5 times the slope;
  // +inf when that is the top bucket or never.
  double turn_threshold(double slope, const simplex_detail::PivotRow& row, const double* cost, const Candidate* extra,
                        size_t extras) const;
  // The crash basis of a cold dual start (see above); false leaves the
  // artificial basis.
  bool crash_basis(const double* cost, const Eigen::Vector3d& b);
  // Phase 1 from an artificial basis, then phase 2.
  Status solve_primal_cold(const double* cost, const Eigen::Vector3d& b, bool keep_bounds, const double* second);

  Columns cols_{};
  Method method_ = Method::Automatic;
  bool used_dual_ = false;
  struct Candidate {
    double ratio;
    double weight;  // |alpha_j| (u_j - l_j): slope lost when column j is passed
    double pivot;   // |alpha_j|
    int column;
  };
  simplex_detail::Scratch<Candidate> candidates_;
  int n_ = -1;
  bool basis_valid_ = false;
  bool warm_started_ = false;
  std::vector<int8_t> status_;
  simplex_detail::Scratch<double> gain_;  // pricing scratch, one per real column
  // Dual ratio test scratch, one per real column: the ratio's numerator
  // max(d_j, 0) (+inf for a non-candidate) and pivot |alpha_j|.
  simplex_detail::Scratch<double> numerator_, pivot_;
  // Dual path: p_j of every nonbasic real column (u_j at its cap, else 0; 0
  // for the basic ones), kept with the statuses for solution_dot.
  simplex_detail::Scratch<double> at_cap_;
  // Whether at_cap_ matches status_ (set by the dual path; the primal path,
  // cold_start and iterate, and seed_basis change status_ alone). The dual start reads a column's
  // old bound from at_cap_, and only a column with a zero reduced cost keeps
  // it: this decides among optimal vertices, never the optimum.
  bool at_cap_current_ = false;
  simplex_detail::Scratch<int> index_;
  mutable simplex_detail::Scratch<int> sample_bucket_;  // turn_threshold's scratch
  mutable simplex_detail::Scratch<double> sample_weight_;
  simplex_detail::Scratch<uint8_t> keep_;  // dual ratio test: 1 for the candidates under the gathering limit
  int basis_[3] = {0, 0, 0};
  Eigen::Vector3d artificial_sign_ = Eigen::Vector3d::Ones();
  bool artificial_fixed_ = false;  // after phase 1: artificials bounded to [0, 0]
  Eigen::Matrix3d binv_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rhs_ = Eigen::Vector3d::Zero();  // b - sum_{j at upper} upper_j a_j
  Eigen::Vector3d xb_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d duals_ = Eigen::Vector3d::Zero();
  double objective_ = 0.0;
  double second_dot_ = 0.0;
  int iterations_ = 0;
  int ratio_tests_ = 0, full_ratio_tests_ = 0, wide_ratio_tests_ = 0;
  mutable std::vector<Entry> support_;
  mutable bool support_built_ = false;
};

const char* to_string(ThreeRowSimplex::Status status);

}  // namespace pullbounds::solve
