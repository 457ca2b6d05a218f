#pragma once
// Certified cells (docs/theory.md §9): for every interval J = [rho_c, rho_c+1] of
// a rho grid, bounds that hold at EVERY rho in J, not only at the grid:
//
//   omega_hi(rho) <= upper.at(rho),  omega_lo(rho) >= lower.at(rho)   for all rho in J,
//
// where at(rho) = constant + sine * sin(rho). Three kinds of cell:
//
// Constant cells (sine = 0), by the second-order relaxation of docs/theory.md §9.
//   In the body frame the class K does not depend on rho; only the moments
//   g_i(omega; rho) do. For a grid node j let N_j = [rho_j-1, rho_j+1] and
//   lift each point's moment at rho_j:
//     G_i(omega) = g_i(omega; rho_j) + E_i,
//     E_i = max over the cells c next to j of M2_ic w_c^2 / 8,
//   M2_ic the curvature bound of mechanics/moment_curvature.h at the point's
//   smallest distance D_ic to the COR over cell c and the node's omega
//   bracket (D from the bounding box of the point's arc). Linear
//   interpolation then gives, for rho in cell c = [j, j+1] at weight lambda,
//     g_i(rho) <= lambda G_i^(j) + (1 - lambda) G_i^(j+1),
//   and, since p is feasible at both ends (the same class),
//     m_max(omega; rho) <= max(Mbar_j(omega), Mbar_j+1(omega)),
//   Mbar_j = max_{p in K} sum p_i G_i^(j). So omega_hi(rho) <= max(root_j,
//   root_j+1), root_j = sup{omega in bracket_j : Mbar_j(omega) >= 0}; the
//   same with lower lifts and m_min for omega_lo.
//   Near the COR the lift is useless: a cell c with D_ic < D*(w_c)
//   (mechanics::zeroth_order_distance: there the lift would exceed r_i) uses
//   |g_i| <= r_i instead, and every node next to such a cell takes
//   G_i = max(r_i, g_i + Ebar_i) (lower: min(-r_i, g_i - Ebar_i)), Ebar_i the
//   largest lift of its other, second-order cells. Consistent across a cell's
//   two ends: if c uses |g| <= r, both its nodes do and g_i <= r_i bounds it;
//   if not, each node's G_i >= g_i(node) + E_ic either way, and the
//   interpolation argument holds. The choice is per cell, so it follows the
//   cell width when cells are refined.
//   The bracket is the union of the bisector brackets over N_j (docs/theory.md §4:
//   omega_hi(rho) lies in its own bracket), so every root the relaxation must
//   cover lies in it, and the cell bound is also clamped to the cell's bracket.
//   COR-inside over a cell: the COR point of the frame at rho sits, in the
//   frame of rho_j, on an arc of radius |x_r| through angles [-d+, d-]. The two
//   COR columns are included wherever that arc meets the region (decided
//   exactly between breakpoints: arc ends crossing edges, vertex radii and
//   edge tangencies inside the angle range). Uncapped classes place them at
//   the three vertices of a triangle containing the arc (every arc point is a
//   convex combination); capped classes keep them at the node and relax the
//   CoP rows to c +- min(1, 2U) R_cor max(d-, d+) (the mass moved, times the
//   chord, R_cor the region's reach from the contact).
//   Lift range: the lifts are needed only where the search relies on Mbar:
//   between the point values at the node's grid points (the relaxed root
//   lies beyond them) and the outer bound found so far; each pass's root
//   narrows that range for the next (see solve_node in the .cpp). The first
//   pass covers only the range beyond a guess (1.3 times the previous node's
//   excess): with no root there, the relaxation with lifts for
//   [guess, bracket end] is negative on it, so the later passes' lifts need
//   hold only up to the guess (a two-link chain, as for the affine levels).
//   Root search valid for the relaxation: the lifted real columns are
//   non-increasing in omega (lifts are constants), but the COR columns move
//   with omega (positions R u_k, moments +-R, R = 1/|omega|), so Mbar_j is
//   monotone on a piece only where they carry no mass. The pieces are
//   scanned from the far end and the outermost sign change is bracketed to
//   the tolerance (the bracket's outer side); then the omega range beyond it
//   is covered by interval relaxations proven infeasible by weak duality
//   (omega_cover.h; NodeProblem::relaxation in the .cpp), which moves the
//   root outwards wherever a feasible omega lies beyond it
//   (CellOptions::cover).
//
// Affine cells (both coefficients free), a tightening of constant cells. The
//   constant bound max(root_j, root_j+1) is a staircase: where the curve has
//   slope s it sits up to |s| delta above it, and a fit that must stay above
//   every cell inherits that offset (the dominant looseness near rho = 0).
//   The interpolation argument above gives more than the max: with the lifts
//   and COR arc of the cell c alone (end problems Mbar_a, Mbar_b at its two
//   ends, lifts valid on an omega range W), for rho = rho_c + t w_c,
//     m_max(omega; rho) <= C_t(omega) = (1 - t) Mbar_a(omega) + t Mbar_b(omega)
//   for omega in W (max of a sum <= sum of the maxima, the class being the
//   same at both ends; COR columns carry constant moments, the same in both).
//   On one COR-free piece both Mbar are non-increasing in omega, so C_t is too.
//   Levels y_1 < ... < y_n below y_max (the constant bound): level k carries
//   lifts valid on its omega interval W_k = [y_k, y_k+1] (y_n+1 = y_max;
//   computed for W_k and the next lower level's interval together, see
//   levels_per_lift),
//   which must lie in one COR piece at each end (else the level holds
//   nowhere); then C_t(y_k) < 0 proves m_max(omega; rho_t) < 0 on all of
//   W_k, where an end's value is Mbar at y_k on a COR-free piece and, on a
//   piece with the COR columns (not monotone there), the interval
//   relaxation's weak-duality bound over all of W_k (omega_cover.h). For
//   uncapped classes with the COR columns in at both ends, each end keeps
//   them at its own axis position only and both values are raised by the
//   penalty of cells/cor_interpolation.h (the duals interpolated across the
//   cell: second order in the width, where the arc's triangle is first).
//   A level holds at t only where every level above it holds as well
//   (a chain: W_k, W_k+1, ..., up to y_max, and beyond y_max the node
//   relaxations), and then omega_hi(rho_t) <= y_k. C_t(y_k) < 0 is linear in
//   t, so each level's set is an interval of t and the chain intersects
//   them. Levels: up to affine_levels evenly between the node roots, which
//   turns the staircase into steps ~ (y_max - y_min) / (n + 1), and, for a
//   spike cell (a node root far beyond the point values at the cell's
//   ends: the node lifts must hold on the whole omega range up to the root,
//   and somewhere in it the COR passes a support point, whose moment is then
//   only |g| <= r), spike_levels + 1 more between the point values, whose
//   narrow intervals W_k keep the lifts small, and a ladder of three levels
//   8, 32 and 128 steps above the curve through which the chain reaches
//   them (the wide interval above the top spike level may not hold by
//   itself). The stored bound is the
//   tightest line in sin(rho) above the staircase (sin is monotone on the
//   cell: checked, else the cell stays constant). Lower mirrors it with
//   m_min. Cost: 2 LP solves per level and side, no root search. Any doubt
//   (a COR breakpoint inside W_k, a failed LP, a clamped constant) keeps the
//   constant, which remains valid.
//
// Sine cells (constant = 0), for the cells that touch rho = 0 or rho = pi
// (there a constant bound would contradict omega(0) = 0 and the fits' f(0) = 0),
// and offered to every other cell near a zero where the conditions below
// hold: such a cell keeps, per side, the tighter of the two valid forms
// (kind = Sine when either side uses it).
//   With s = sin rho and nu = omega / s, the problem divided by s reads
//     H_p(nu) = sum p_i q_i(nu) - d,   q_i = (g_i(nu s) - g_i(0)) / s
//            = -nu x2_i^2 int_0^1 |v(x_i; t nu s)|^-3 dt,
//   the same for either sign of s (dividing by s < 0 swaps max and min; the
//   bisector bracket becomes nu in [-2/d, 0] either way). For nu <= 0 and
//   |v| in [1 - |nu| S r_i, 1 + |nu| S r_i] (S = max |s| on the cell):
//     |nu| X2min_i^2 (1 + |nu| S r_i)^-3 <= q_i <= |nu| X2max_i^2 (1 - |nu| S r_i)^-3,
//   X2min/X2max the extreme |x2| over the point's arc. Both bounds are
//   non-increasing in nu while (2/d) S r_max < 1/2 (checked; otherwise the
//   cell falls back to a constant cell), and the COR stays outside the
//   region (|x_r| >= d / (2 S) > R_cor, checked). The roots nu_hi, nu_lo of
//   the relaxed problems give omega_hi(rho) <= nu s and omega_lo(rho) >= nu' s
//   on the whole cell, an excess of O(delta^2) that vanishes at the equilibrium.
//
// Every root is computed in the scaled frame of FrameProblem; a round-off
// allowance kCellRoundoff (scaled units) is added to every lift.
// Thread-safe: no shared state; one call per task.

#include "mechanics/support_set.h"
#include "solve/bound_result.h"

#include <string>
#include <vector>

namespace pullbounds::solve {

struct CellBound {
  double constant = 0.0;  // rad/m
  double sine = 0.0;      // rad/m per unit sin(rho)
  double at(double rho) const;
};

using pullbounds::CellKind;  // pullbounds/cell_set.h

struct CellResult {
  BoundStatus status = BoundStatus::Ok;
  CellKind kind = CellKind::Constant;
  CellBound upper;  // omega_hi(rho) <= upper.at(rho) on the cell
  CellBound lower;  // omega_lo(rho) >= lower.at(rho) on the cell
};

struct CellOptions {
  double tolerance = 1e-10;  // rad/m, on every root (outer side returned)
  int max_evaluations = 200; // per root
  // Adaptive refinement: a cell is halved when its constant form's excess
  // over the larger point value at its ends (upper; smaller for lower) and
  // then its final form's (affine, COR interpolated: the largest distance
  // beyond the point values at its ends and midpoint) both exceed
  // refine_tolerance + refine_relative |omega|, at most max_refine_depth
  // times (0: never; gross cells: max_gross_depth below); E times over the
  // tolerance, ceil(log4 E) times at once. The constant form is first order
  // in the width where the COR carries mass (its node roots enclose the COR
  // arc over both neighbours); the final form is second order there too, so
  // it is what decides. The tolerance is loose because the final forms come
  // out far tighter than it (the MIT table's median gaps are 2e-3 to 5e-3
  // rad/m): it only catches the steps and spikes the levels cannot follow.
  double refine_tolerance = 0.05;  // rad/m
  double refine_relative = 5e-3;
  int max_refine_depth = 3;
  // Gross cells (excess above gross_excess + gross_relative |omega|, rad/m) may
  // be halved up to max_gross_depth times: where a node's point solve puts the
  // COR on a support point, that point's moment is only |g| <= r over the
  // whole lift range and the cell can sit at the bracket end (omega = 0 at
  // the top of a diagonal-symmetric square, 7.9 rad/m beyond the curve);
  // two more halvings (width ~2.5e-4 rad at a table's grid) let the spike
  // levels prove the curve in most of them. Few cells are that loose, so
  // this costs little; a sixth halving tightened the MIT table's certified
  // gaps by less than 1% (p95) for 0.8% more cells.
  int max_gross_depth = 5;
  double gross_excess = 1.0;     // rad/m
  double gross_relative = 0.1;
  // Judging a cell, stop its affine levels as soon as they show that its
  // final form lies beyond the excess at which it is halved the most times
  // this pass may halve it: at an end of the cell the staircase is final
  // once the chain of levels has left that end, and a line that replaces a
  // side lies above it; where no line does, the cell is judged by its
  // constant form (against the larger end point value), so that excess must
  // be beyond too. The split decisions are the same either way; only the
  // work on cells that are split anyway is saved.
  // false: every judged cell is finished (for tests of that equivalence).
  bool abandon_split_cells = true;
  // For tests: every abandoned cell is also finished, on the same inputs, and
  // a different split decision counted (CellCertificate::abandon_mismatches).
  // The extra work changes the warm starts of later solves, so the cells are
  // not bit-identical to a run without it.
  bool verify_abandoned = false;
  // Affine cells (see the header): up to affine_levels levels per side, spaced
  // so that a step is about affine_step + affine_relative |omega| (rad/m); 0
  // levels keeps every cell constant.
  int affine_levels = 24;
  double affine_step = 2e-4;      // rad/m
  double affine_relative = 2e-4;
  // Spike cells (the larger node root more than 4 steps beyond the larger point
  // value at the cell's ends): spike_levels + 1 more levels between the
  // point values (see the header); 0: none.
  int spike_levels = 16;
  // Affine levels taken top down in groups of this many share one lift pass
  // per end: the lifts are computed for the omega range of the whole group
  // (the union of its levels' intervals W_k) and serve each of them. Sound
  // because lifts computed for a wider omega range hold on all of it, so on
  // W_k: its COR segment contains W_k's, so each point's distance D to it is
  // at most the distance to W_k's, and both what a point then takes, the
  // curvature lift M2(D) w^2 / 8 (M2 non-increasing in D) or |g| <= r below
  // the zeroth-order distance, bound its moment for every omega of the range.
  // 2 halves the lift passes (on the MIT sweep: 23% less CPU time, 0.9% more
  // cells, the certified gaps the same to 3 digits); the wider ranges loosen
  // only cells whose lifts change within two levels' intervals (next to a
  // support point the COR passes). 1: each level its own lifts. In [1, 64].
  int levels_per_lift = 2;
  // Prove every node root outermost by the omega covering (omega_cover.h):
  // the node relaxation is monotone on a piece only where its COR columns
  // carry no mass. false: the monotone scan alone (for tests of that gap).
  bool cover = true;
  int cover_max_lps = 5000;  // per node root; beyond it the root is its search range's end
};

struct CellCertificate {
  std::vector<double> rho;        // the cell grid: the input grid plus the nodes refinement added
  std::vector<CellResult> cells;  // size rho.size() - 1; cell c is [rho[c], rho[c+1]]
  long evaluations = 0;           // LP solves
  long covers = 0;                // node roots covered (omega_cover.h)
  long cover_lps = 0;             // LP solves of the coverings (counted in evaluations too)
  long unproven_covers = 0;       // coverings that hit their work limit (their root is the range's end)
  long abandoned = 0;             // judged cells whose affine levels stopped early (split anyway)
  long abandon_mismatches = 0;    // CellOptions::verify_abandoned: of those, decided otherwise when finished
  std::string message;            // first failure, empty when every cell is Ok or infeasible
};

// Point solves at the grid nodes (the sweep has them already); the cells use
// them to narrow the omega range their lifts must cover.
struct NodeValues {
  std::vector<double> omega_lo, omega_hi;  // rad/m, one per node
  std::vector<BoundStatus> status;
};

// The grid `rho` with nodes added geometrically (halving) next to every zero
// of sin that is a node, until the cells touching it meet the sine-cell
// conditions above, so that they can vanish at rho = 0 and pi. Nodes of `rho`
// are kept (same values); at most kMaxSineRefinements per zero.
inline constexpr int kMaxSineRefinements = 30;
std::vector<double> refine_for_sine_cells(const mechanics::SupportSet& set, const std::vector<double>& rho);

// For tests: one evaluation of the lifted node relaxation (Mbar_j above, the
// function the node searches find roots of) at node `rho` with cell widths
// dminus, dplus, lifts valid on the scaled omega range [range_lo, range_hi],
// at scaled omega w, the COR columns included when `cor`: its value and
// envelope-theorem derivative as the root search sees them (F for Upper is
// Mbar, for Lower the min form), and the mass on the COR columns.
struct NodeRelaxationValue {
  bool ok = false;
  double value = 0.0, derivative = 0.0, cor_mass = 0.0;
};
NodeRelaxationValue node_relaxation(const mechanics::SupportSet& set, double rho, double dminus, double dplus,
                                    double range_lo, double range_hi, BoundSide side, double w, bool cor);

// rho: strictly increasing, spacing < pi/2 (throws std::invalid_argument otherwise).
// Without `nodes` the point solves are made here (FastSolver, same tolerance).
CellCertificate certify_cells(const mechanics::SupportSet& set, const std::vector<double>& rho,
                              const CellOptions& options = {}, const NodeValues* nodes = nullptr);

}  // namespace pullbounds::solve
