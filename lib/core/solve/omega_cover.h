#pragma once
// The outermost feasible omega, proven (docs/theory.md §4.3): a covering of
// the omega range between a bound found by a root search and the end of the
// range searched by intervals on which the problem is proven infeasible.
//
// Why a root search is not enough. For a distribution on FIXED points the
// moment M_p(omega) is non-increasing (§4.1), but the two COR columns sit at
// (x_r(omega), 0), x_r = -1/omega, with moments -+|x_r(omega)|: a p that puts
// mass on them is a different point set at every omega. So wherever the COR
// lies inside the region, m_min and m_max need not be monotone, and the
// feasible set can have pieces beyond the first root that no monotone search
// (nor the paper's Algorithm 1) visits. Example: the 90 mm square, 4 mm grid,
// press-pull CoP at weight 0.99 toward (-0.009, -0.045), exact class,
// rho = 0.14: the searches stop at omega_lo = -291.9 rad/m, but omega is
// feasible on about [-429.8, -400] as well.
//
// The interval relaxation (point problem; the cell solver's node problem
// has its own, cell_solver.cpp). Lower end (F = m_min; omega infeasible
// where F > 0), interval I = [a, b] on one side of omega = 0:
//   - every real point has dg_i/domega = -x2_i^2 / |v_i|^3 <= 0 (at a point
//     on the x-axis g_i steps from +|x1| down to -|x1| through the model's
//     value 0 at the COR), so g_i(omega) >= g_i(b) on I;
//   - a COR column's (position, moment) is (x_r, -|x_r|) or (x_r, +|x_r|),
//     both linear in x_r on one side of 0: the column at any omega of I is a
//     convex combination of itself at a and at b, moment included.
// Uncapped classes: the real points at costs g_i(b) and the four COR
// columns (both moments at both ends) are an LP whose minimum is <=
// m_min(omega) for every omega in I, where the COR is inside anywhere on I;
// the relaxation's only slack is the real points'. Capped classes (cap U):
// four columns of cap U would let 2U sit on each moment, a slack that does
// not vanish with |I|; so the two columns stay at one end with moments
// -R_max and +R_min (R = |x_r| over I) and the CoP's x-row is ranged by
// min(1, 2U) |x_r(a) - x_r(b)|, what the COR mass can shift over the
// segment (docs/theory.md §9's ranged rows, over omega instead of rho). If the LP's
// minimum is > 0, no omega in I is feasible. The upper end mirrors it with
// the negated costs at a (so one code path serves both). Where the COR stays
// outside on all of I the relaxation is the point LP at the interval's
// inner end, i.e. the monotone argument: one LP settles a COR-free stretch.
//
// Rigour. "> 0" is proven, not estimated: the LP is solved by the simplex,
// and its duals (or those of a nearby interval) are fed to weak duality
// (weak_dual_bound.h), which bounds the exact optimum of the LP with the
// costs as given, with its own rounding margin. The point problem's costs
// are lower bounds of the true moments: the computed g_i less a bound on
// moment()'s rounding error,
//   |fl(g) - g| <= 32 u r (1 + (1 + |omega| r) / s),  u = 2^-53,
// r = |x_i| and s the computed speed |v_i| (componentwise error analysis of
// mechanics::moment: v has absolute error <= 2u (|omega| r + s), the speed
// 5u (|omega| r + s), the cross product 8u r (|omega| r + s), hence
// 13u r (|omega| r + s) / s + u r for the quotient; a factor 2 spare), and
// never below -r (1 + 4u), since |g| <= |x| for a unit friction force. The
// COR columns' moments and positions are rounded outwards by 4u. What is
// not covered: the problem itself is the one in floating point (the
// support points and CoP as FrameProblem holds them, after the rotation to
// the contact frame), as for every solver here.
//
// Whether the COR can be inside on I is decided conservatively from the
// region's edges in the frame: the segment S of COR positions meets the
// region unless no edge crosses the x-axis within a rounding margin of S and
// S's midpoint is outside (a segment that crosses no boundary is inside or
// outside as a whole).
//
// The covering (cover_beyond). From the root r towards the end E of the
// range: the interval next to the settled frontier x is tried; proven, the
// frontier moves to its far end and the next interval is twice as wide;
// not proven, F is evaluated at its far end: if that omega has the feasible
// sign, a root lies beyond it and a root search on [E, far end] finds the
// new bound (it moves outwards and the covering goes on from there),
// otherwise the interval is cut to a quarter. COR-free stretches are taken
// whole (the relaxation does not depend on their length). Next to a root F
// is within rounding of 0 and nothing proves F's strict sign on [x - h, x)
// for any h: an interval narrower than a quarter of the tolerance that
// fails, or a COR-free stretch that fails, moves the bound outwards past it
// (a quarter tolerance, then twice as far at each further step until an
// interval is proven): the bound is then further out by that much, and
// still valid.
//
// Work limit: max_lps LP solves per end (relaxations and evaluations
// together). A covering that cannot close within it reports E, which is
// always valid, with proven = false: never a guess.

#include "solve/frame_problem.h"
#include "solve/monotone_root.h"
#include "lp/three_row_simplex.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace pullbounds::solve {

struct CoverOptions {
  double tolerance = 1e-10;  // rad/m: roots the covering finds, and its first step over
  int max_lps = 20000;       // LP solves per end before reporting the range's end
  int max_root_evaluations = 200;
  // Every broken rule as "CoverOptions::field = value: rule" (empty: valid).
  std::vector<std::string> validate() const;
};

struct CoverResult {
  bool ok = true;        // false: an LP failed in a root search (message says why)
  bool proven = true;    // false: the work limit was reached; end = the range's end
  double end = 0.0;      // the proven bound, in the caller's units (moved outwards where a feasible omega was found)
  int lps = 0;           // LP solves (relaxations and evaluations)
  int certified = 0;     // intervals proven by duals at hand, without an LP solve
  int intervals = 0;     // intervals proven
  int moves = 0;         // times a feasible omega beyond the frontier moved the bound outwards
  int skips = 0;         // steps over unprovable stretches next to a root
  std::string message;
};

// What the covering needs of a problem (scaled omega, one side of 0 per interval).
class CoverProblem {
 public:
  virtual ~CoverProblem() = default;
  // The relaxation on [a, b] in min form (see the header): columns, costs
  // and right-hand side whose exact LP optimum is <= sign F(omega) for every
  // omega in [a, b] (sign = +1 for the lower end, -1 for the upper). False:
  // no relaxation can be formed there (the interval is then not proven).
  struct Relaxation {
    ThreeRowSimplex::Columns columns{};
    const double* cost = nullptr;
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    // The columns are laid out as the problem's point_lp() expects (its
    // evaluations' layout): that LP, warm from the evaluations, may solve it.
    bool point_layout = false;
  };
  virtual bool relaxation(RootEnd which, double a, double b, Relaxation& out) = 0;
  // F at omega (the function whose root search gave the end), with its
  // envelope derivative; the caller counts it as one LP solve.
  virtual RootEval evaluate(RootEnd which, double omega) = 0;
  // Whether the COR columns may be present anywhere on [a, b] (false only when proven absent).
  virtual bool cor_may_be_inside(double a, double b) const = 0;
  // The LP of the evaluations (nullptr: none to share).
  virtual ThreeRowSimplex* point_lp() { return nullptr; }
};

// The covering's state carried between calls (an LP kept warm, the last
// duals): only speed depends on it. Not thread-safe.
struct CoverProver {
  ThreeRowSimplex lp;
  Eigen::Vector3d duals = Eigen::Vector3d::Zero();
  bool have_duals = false;
  // Whether the relaxation on [a, b] proves the infeasible sign; counts an LP
  // solve in `lps` or a proof by the held duals in `certified`.
  bool prove(CoverProblem& problem, RootEnd which, double a, double b, int& lps, int& certified);
};

// Covers (root, end] (upper) or [end, root) (lower) in scaled units; `jumps`
// are where F may jump (increasing), `tolerance` scaled. `end` must be on
// the root's outer side (>= root for the upper end). result.end is scaled.
CoverResult cover_beyond(CoverProblem& problem, CoverProver& prover, RootEnd which, double root, double end,
                         const std::vector<double>& jumps, double tolerance, const CoverOptions& options);

class PointProblem;

// The point problem's covering (FastSolver, the reference solver).
class OmegaCover {
 public:
  explicit OmegaCover(const CoverOptions& options = {});
  ~OmegaCover();
  OmegaCover(OmegaCover&&) noexcept;
  OmegaCover& operator=(OmegaCover&&) noexcept;
  // fp: the problem; which: the end; root (rad/m): a bound found by a root
  // search (on the infeasible side of a sign change), covered up to the
  // bisector bracket's end (docs/theory.md §4.2: nothing beyond it is feasible).
  // `duals` (optional): the root LP's duals, tried first on the first
  // interval. `point_lp` (optional): an LP of the point problem's layout
  // (fp's points, then the two COR columns) to solve the evaluations and
  // COR-free relaxations, e.g. the root search's own, warm at the root.
  // result.end is in rad/m.
  CoverResult cover(const FrameProblem& fp, RootEnd which, double root, const Eigen::Vector3d* duals = nullptr,
                    ThreeRowSimplex* point_lp = nullptr);

  // For tests: whether the relaxation proves the end's infeasible sign on
  // the scaled interval [a, b] (one side of 0), with a fresh LP.
  bool prove_interval(const FrameProblem& fp, RootEnd which, double a, double b);

 private:
  CoverOptions options_;
  CoverProver prover_;
  std::unique_ptr<PointProblem> problem_;  // buffers kept between calls
};

}  // namespace pullbounds::solve
