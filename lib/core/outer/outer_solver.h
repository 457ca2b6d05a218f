#pragma once
// Outer bounds for the continuous object (docs/theory.md §10), valid for every
// rho of an interval J = [rho_a, rho_b] (docs/theory.md §9; a point when rho_a = rho_b):
//
//   outer_lo <= omega_lo^cont(rho) <= omega_hi^cont(rho) <= outer_hi   for all rho in J,
//
// where omega^cont are the ends of the feasible set of the continuous class
// on the region itself (outer/outer_cells.h), not of its grid points.
//
// 1. One certified point is enough. For every x the moment g(x; omega) is a
//    non-increasing (at the COR set-valued, monotone) function of omega, so
//    for every measure mu the moment M_mu(omega) is too, and so is m_max =
//    sup over the class and selections. If some omega* has m_max(omega*; rho)
//    < 0 for every rho in J, then every omega > omega* is infeasible on J:
//    omega_hi^cont <= omega* on J (lower end mirrored). The relaxation below
//    need not be monotone in omega, and no bracket has to be trusted: a bound
//    rests only on the certificate at the omega it returns.
//
// 2. The relaxation at one omega. Cell i (outer/outer_cells.h: conv(C_i &
//    R), a convex polygon in its square) is split into leaves (recursively
//    quartered near the COR, see 4; a quarter of a polygon is the polygon
//    clipped to the quarter square). A leaf L, polygon P_L, linearisation
//    point x_L (centre of P_L's bounding box), carries mass q = mu(L) with
//    centre of mass y in P_L; (q, q y) is a convex combination of P_L's
//    vertices with weights summing to q. Its moment integral is bounded in
//    one of two ways, chosen per leaf and used at both ends of J:
//    - first order (P_L at a positive distance from the COR over all of J):
//      at each end e, int_L g(x; rho_e) dmu <= q (g_e(x_L) + E) +
//      grad g_e(x_L) . q (y - x_L), E = H r_L^2 / 2 (cell_moment.h; r_L the
//      largest |vertex - x_L|), affine in (q, q y): the leaf becomes one
//      column per vertex with value g_e + grad g_e . (vertex - x_L) + E;
//    - zeroth order: int_L g dmu <= q S, S the box bound of cell_moment.h on
//      a box containing P_L at every rho of J: the same columns, value S.
//    The leaf takes the form whose least favourable column is the tighter
//    bound; a leaf far from the COR (d_min > kFarLeaf (r_L +
//    r w), outer_detail.h) takes the first order without evaluating the
//    zeroth: either form is valid, and there the first order is the tighter
//    in the LP (its columns follow g across the leaf).
//    Columns at the vertices of conv(C_i & R), not at the square's corners:
//    a square can overhang the outline by h/2, which would cost O(h).
//    The CoP rows stay equalities (sum of weight * vertex = sum of q y = c).
//    In the fraction class each leaf's mass is capped by Q_L = area(P_L) /
//    (f area(R)) (>= its share of R: the density bound holds on every
//    subset), and a leaf that is a whole square is also *pinned*: a mass q
//    of density <= Q_L / s^2 has its centre within (s/2) min(q, Q_L/4,
//    Q_L - q) / q of the square's centre per axis, so its sites are the
//    corners at mass Q_L/4, the corners at s/6 at mass 3 Q_L/4 and the centre
//    at mass Q_L (vertex columns would let a full cell's mass sit at a
//    corner: an O(h) error). Each column k has a mass cap u_k and a group G
//    (the leaf; the cell for uncapped classes) shares them:
//      Mbar_e(omega) = max { sum_k w_k V_ek : w >= 0, sum w = 1,
//                            sum w_k y_k = c, sum_{k in G} w_k / u_k <= 1 }.
//    Over the rho cell (docs/theory.md §9), for rho = (1 - t) rho_a + t rho_b and a
//    first-order leaf, g(x; rho) <= (1 - t) g(x; rho_a) + t g(x; rho_b) + E_rho,
//    E_rho = M2 (rho_b - rho_a)^2 / 8 (moment_curvature.h, at the leaf's
//    largest radius and smallest distance to the COR over J), added to E; a
//    zeroth-order leaf is bounded by S throughout. The same measure is
//    feasible at both ends (the class lives in the body frame), so
//      m_max(omega; rho) <= (1 - t) Mbar_a + t Mbar_b <= max(Mbar_a, Mbar_b).
//
// 3. The certificate. Mbar_e is an LP whose optimum we do not trust; weak
//    duality gives, for ANY lambda in R^2 (the CoP rows' multipliers),
//      Mbar_e <= lambda . c + K(lambda),
//      K = max { sum_k w_k a_k(lambda) : w >= 0, sum w = 1, group rows },
//      a_k(lambda) = V_ek - lambda . y_k,
//    a fractional knapsack (uncapped: K = max_k a_k; capped: per group the
//    upper concave envelope of (0, 0) and (u_k, u_k a_k), whose pieces are
//    taken by decreasing slope until the mass is 1; a pinned square whose
//    values are affine in the site has three pieces in closed form, slopes
//    A + t, A, A - t over masses Q/4, Q/2, Q/4, knapsack_pricer.h), evaluated
//    by a weighted selection (expected O(n): a band of slopes around the
//    end problem's last split, or estimated from a sample, see
//    knapsack_pricer.h) with a round-off allowance. lambda comes from ThreeRowSimplex solves of
//    restricted LPs (their values are attained, i.e. lower bounds; the rounds
//    stop when the two bounds meet):
//    - uncapped classes: column generation, per group the best column under
//      the current lambda plus the previous solution's columns;
//    - fraction class: Dantzig-Wolfe over the group rows: the knapsack fills
//      are the extreme points of {w >= 0, sum w = 1, group rows}, a
//      three-row master mixes those found so far, its duals price the next.
//      A master that cannot reach the CoP falls back to the LP with every
//      column capped by its own u_k (a relaxation: its infeasibility
//      proves the continuum class empty).
//      Fill pools: whether w is a point of {w >= 0, sum w = 1, group rows}
//      depends on the columns' caps and groups only, not on omega, rho or
//      the positions, so each end problem keeps its last master's fills (as
//      weights on columns) for the next evaluation, re-valued there (CoP
//      and value recomputed from the weights) instead of starting from
//      seeds; where a cell's leaves changed, a fill's mass in that cell is
//      spread over the new leaves in proportion to their caps (their caps
//      sum to the cell's area / (f area(R)) >= that mass). They only start
//      the master: its value is one they attain, and every certificate
//      still comes from a knapsack at some lambda. A master that does not
//      converge (many near-equal fills make its bases ill-conditioned) is
//      restarted without the pool, and a fill equal to a master column is
//      dropped. (Acrylic bench, fraction 0.25: 128,700 -> 19,500 knapsacks
//      for 201 rho cells.)
//    The smallest certificate wins.
//
// 4. Refinement near the COR. Far from the COR, E = O(h^2) and the bound is
//    second-order tight; next to it H ~ r / D^2 explodes. A leaf may be
//    quartered while its error estimate min(E, S_hi - S_lo) exceeds
//    refine_share times that of a cell at unit distance (0.79 h^2 + 0.64 w^2
//    in units of the object's reach), down to max_refine_depth levels; below
//    that the zeroth-order bound, whose excess is at most the leaf's
//    diameter, closes the gap. Applied everywhere, the rule quarters every
//    leaf in rings around the COR, where most leaves then are.
//    Guided refinement (solve() on uncapped classes, the default) splits only
//    the leaves that decide the certificate: after each certificate, the
//    leaves of the restricted LP's solution (the primal) and those with a
//    column at the certificate's maximum of a_k(lambda) (kHotMargin) are
//    opened where the rule allows a split, and the certificate is taken
//    again, until none opens. Any partition is a valid relaxation, so every
//    certificate on the way is valid. At the end the primal uses only
//    leaves that the full rule keeps too, with the same columns, so it is
//    feasible for the fully refined LP: where the rounds of 3 have met
//    (certificate = primal), the certificate is at most the full
//    refinement's optimum, i.e. at least as tight. The opened nodes persist
//    through the rho cell's evaluations, and the paths to the last hot
//    leaves are opened again at the next rho cell. (Acrylic bench, exact:
//    ~1,040 leaves per evaluation instead of ~11,000, the same cells to the
//    root tolerance 1e-4.) The fraction class refines in full: its knapsacks,
//    not its leaves, are its cost (guided, with the leaves of its fills, it
//    kept the same cells on 2/3 of the leaves and was no faster for the
//    extra rounds). certificate() and relaxation() always use the full rule.
//
// 5. Root search (scaled units of FrameProblem: lengths / L, omega * L, with
//    L the reach of the cell corners from the contact). Upwards from a start
//    (the inner bound, which lies inside the continuous interval for the
//    exact and Peshkin classes; outer_envelope.h moves it by a prediction):
//    steps growing 4x, or to the secant's root when the values approach
//    zero (at most kSecantGrowth x), until the certificate is
//    negative, then Illinois regula falsi between the last unproven and the
//    proven point until they are within `tolerance`; the proven point is
//    returned. Mirrored downwards for the lower end. The first step is a
//    Newton step with the certificate's slope at the side's previous root
//    (neighbouring rho cells have similar relaxations), aimed 0.45 tolerance
//    past the predicted root, and each regula falsi trial is moved 0.45
//    tolerance towards the end farther from it, so that an accurate
//    interpolation closes the bracket in two evaluations. Starts and steps
//    change only the work: the result rests on the certificate at the point
//    returned.
//
// 6. Sine cells (next to rho = 0 and pi, where omega vanishes and a constant
//    bound over a cell could not be dominated by fits with f(0) = 0). The
//    inner form (cell_solver.h, "Sine cells") divided the problem by
//    s = sin(rho): with nu = omega / s, at every rho of J
//      m_mu(nu s; rho) / s = H_mu(nu; rho) = int q(x; nu, rho) dmu - d,
//      q = (g(x; nu s) - g(x; 0)) / s = u x2^2 I,  u = -nu >= 0,
//      I = int_0^1 |v(x; t nu s)|^-3 dt,
//    (docs/theory.md §4: dg/domega = -x2^2 / |v|^3, |v|^2 = 1 + 2 omega x1 + omega^2 |x|^2;
//    int g(x; 0) dmu = g(c; 0) = -d s exactly, g(.; 0) being linear and the
//    CoP fixed), x2 the point's second contact-frame coordinate at rho, r
//    its distance to the contact, S = max |s| on J, d = |c - contact|. q is
//    non-increasing in nu for either sign of s (g is non-increasing in
//    omega), so the feasible nu lie between the ends nu_lo <= nu_hi of
//    {max H >= 0} and {min H <= 0}, inside the bisector bracket [-2/d, 0]
//    (docs/theory.md §4), and omega_hi <= nu_hi s, omega_lo >= nu_lo s for s > 0 (the
//    two swap for s < 0): bounds that vanish at the zero, as the truth does.
//    A certificate at one nu again proves a whole side (1 above).
//    With a = omega x1 over the leaf and the cell (omega = nu s over s's
//    range, x1 over the vertices' arcs) and b = omega^2 r^2:
//      fmin = int_0^1 (1 + t (2 a_max + b_max))^-3/2 dt <= I <= int_0^1 (1 + 2 t a_min)^-3/2 dt = fmax
//    (|v|^2 >= 1 + 2 t a_min, and <= 1 + t (2 a_max + b_max) for t in [0, 1]),
//    both 2 / (p (p + 1)), p = sqrt(1 + e): first order 1 - 1.5 omega x1,
//    the truth's own. An evaluation at nu is valid only when every leaf has
//    1 + 2 a_min >= 0.1 (then |v| > 0 on the whole path 0 -> omega: no COR on
//    the leaf either); otherwise it proves nothing (counted as unproven).
//    The leaf bounds (leaves = the cells, no refinement):
//    - x2(y; rho)^2 over rho in J: |d^2/drho^2 x2^2| = 2 |x1^2 - x2^2| <= 2 |y|^2,
//      so x2(y; rho)^2 lies within r_L^2 w^2 / 4 of the interpolation
//      (1 - t) x2(y; rho_a)^2 + t x2(y; rho_b)^2 (w = rho_b - rho_a, r_L the
//      leaf's largest vertex distance), and the two end problems bound
//      every rho of J as in 2.
//    - upper, at an end: int_L x2^2 dmu <= sum_k w_k x2(v_k)^2 for the vertex
//      weights of mu (x2^2 is convex: below its chord); on a pinned square
//      (fraction class, 2) int_L x2^2 dmu = q x2(ybar)^2 + q Var <= sum_k u_k
//      x2(site_k)^2 + q s^2 / 2 (the sites' convex combination is ybar; the
//      variance of x2 over a square of side s is at most (s sqrt 2 / 2)^2).
//      Column value u fmax_L (x2(site)^2 + r_L^2 w^2 / 4 [+ s^2 / 2]) - d.
//    - lower: int_L x2^2 dmu >= q x2(ybar)^2 (Jensen) >= q (2 z x2(ybar) - z^2),
//      z = x2(x_L), the tangent at the leaf's centre, which is affine in
//      ybar, so every column takes its own site's value: column value
//      -(u fmin_L (2 z x2(site) - z^2 - r_L^2 w^2 / 4)) + d (max form of -H),
//      valid because q >= u fmin x2^2 pointwise (x2^2 >= 0); its round-off
//      allowance is one per leaf (at a bound on the term over the leaf), so
//      the values stay affine in the site and pinned squares take the
//      pricer's closed form.
//    Search: bracketed Illinois regula falsi on [-2/d, 0] between a proven
//    and an unproven nu; the upper side is proven at nu = 0 (H = -d); the
//    lower side's proven end is the most negative nu that is valid for sure
//    (|nu| S r_max <= 0.45) and, if not proven there, is clamped at -2/d
//    (the bracket). After the first sine cell of a set, the search starts at
//    the side's previous root and expands (4x, or to the secant's root as
//    in 5) towards the bracket's ends until the sign changes, instead of
//    evaluating both ends. The root
//    tolerance on nu is `tolerance` / S: the bound nu sin(rho) is then within
//    `tolerance` of the relaxation's, as for the constant form.
//
// Empty classes: the LP with every column capped by its own u_k decides
// emptiness when it is infeasible; otherwise, when the class is empty, both
// ends' certificates hold everywhere, the searches return outer_lo > outer_hi,
// which proves the feasible set empty: status InfeasibleClass.
//
// Inner <= continuous <= outer holds as a theorem for exact and Peshkin (a
// discrete distribution on the support points, COR points included, is a
// measure on R). For the fraction class the discrete model caps atoms at
// 1 / (f N) while the continuum caps density; neither contains the other, so
// there "outer contains inner" is measured, not implied.
//
// Not thread-safe: one OuterSolver per thread. Deterministic for a given
// sequence of calls (the CoP multipliers and fills of the last call seed the next).

#include "outer/fill_pool.h"
#include "outer/knapsack_pricer.h"
#include "outer/outer_cells.h"
#include "outer/outer_column.h"
#include "outer/outer_relaxation.h"
#include "mechanics/moment_curvature.h"
#include "solve/bound_result.h"
#include "lp/three_row_simplex.h"

#include <limits>
#include <string>
#include <vector>

namespace pullbounds::solve {

struct OuterOptions {
  double tolerance = 1e-6;    // rad/m: the returned end is within this of the relaxation's root
                              // (sine cells, 6: nu within tolerance / S, so the bound nu sin(rho) is)
  int max_evaluations = 120;  // per end
  int max_expansions = 40;    // 4x steps looking for a proven point
  int max_refine_depth = 8;   // leaves down to h / 256
  double refine_share = 1.0;  // see 4 above
  int max_rounds = 30;        // column-generation rounds per end problem (3 above)
  bool guided_refinement = true;  // solve(): split only the leaves that decide the certificate (4 above)
  std::vector<std::string> validate() const;  // "OuterOptions::field = value: rule" each
};

struct OuterResult {
  BoundStatus status = BoundStatus::Ok;
  double outer_lo = 0.0;  // rad/m
  double outer_hi = 0.0;  // rad/m
  int evaluations = 0;    // certificate evaluations (each: one or two end problems)
  int leaves = 0;         // leaves of the last evaluation (cells after refinement)
  std::string message;
  bool usable() const { return status == BoundStatus::Ok; }
};

// Sine cells (6): per side, the nu (rad/m per unit sin; NaN: none) that the
// side's result must beat to be of use (nu_hi < nu_hi target, nu_lo > nu_lo
// target; e.g. where the sine form would beat a constant bound).
struct OuterSineTargets {
  double nu_lo = std::numeric_limits<double>::quiet_NaN();
  double nu_hi = std::numeric_limits<double>::quiet_NaN();
};

class OuterSolver {
 public:
  explicit OuterSolver(const OuterOptions& options = {});  // throws std::invalid_argument on bad options

  // Bounds valid for every rho in [rho_a, rho_b] (0 <= rho_b - rho_a < pi/2).
  // lo_start <= hi_start (rad/m): where the searches start, e.g. the inner
  // bounds; any values give valid results, good ones give fewer evaluations.
  OuterResult solve(const mechanics::OuterSet& set, double rho_a, double rho_b, double lo_start,
                    double hi_start);

  // The certificate of 3 at one omega (rad/m): an upper bound on m_max
  // (side Upper) or a lower bound on m_min over J (Lower), in metres (moment per
  // unit normal force). `empty` when the continuum class is proven empty.
  struct Certificate {
    bool ok = false;
    bool empty = false;
    double value = 0.0;
    double primal = 0.0;  // best restricted LP value (a value the relaxation attains), metres
    int prices = 0;       // pricing passes over the columns behind it (work; the fill pools save most)
  };
  Certificate certificate(const mechanics::OuterSet& set, double rho_a, double rho_b, double omega, BoundSide side);

  // Sine cell of 6 over [rho_a, rho_b] (0 < rho_b - rho_a < pi/2).
  // applicable = false when sin changes sign inside or the conditions of 6 fail
  // (then use solve() or a narrower cell); else, with s = sin(rho),
  //   nu_lo s <= omega_lo^cont <= omega_hi^cont <= nu_hi s  (s > 0; swapped for s < 0)
  // on the whole cell, nu in rad/m per unit sin(rho).
  struct SineResult {
    bool applicable = false;
    double speed = 0.0;  // (2/d) S r_max: applicable when below max_speed; +inf if d = 0
    BoundStatus status = BoundStatus::Ok;
    double nu_lo = 0.0, nu_hi = 0.0;
    int evaluations = 0;
    std::string message;
  };
  // The bound of I is first order in the speed: a smaller max_speed (narrower
  // cells) gives tighter cells. Any speed is valid: each evaluation checks
  // its own leaves (6), an invalid one counts as unproven.
  // Targets (OuterSineTargets): a side is first certified at its target;
  // unproven there, its search is skipped and it returns its trivial end
  // (nu_hi = 0, where H = -d; nu_lo = -2/d, the bisector bracket), both
  // valid; proven, the search starts there.
  SineResult solve_sine(const mechanics::OuterSet& set, double rho_a, double rho_b,
                        double max_speed = std::numeric_limits<double>::infinity(), const OuterSineTargets& targets = OuterSineTargets());

  // The relaxation of 2 itself at one omega (rad/m), for independent checks
  // (tests, the reference path): the columns of every leaf, body frame.
  // Upper: value_a/value_b bound g from above at rho_a/rho_b; Lower: from below.
  // Leaf L's columns are those with leaf[k] == L (contiguous); for every mass
  // q in L with centre of mass y = sum_k w_k position_k (w >= 0, sum w = q),
  //   int_L g(x; rho) dmu <= (>=) sum_k w_k ((1 - t) value_a[k] + t value_b[k]),
  // rho = (1 - t) rho_a + t rho_b. The masses u_k of a group's columns obey
  // sum_k u_k / column_cap[k] <= 1 (column_cap = group_cap for vertex columns).
  struct Relaxation {
    std::vector<mechanics::Vec2> position;  // metres, body frame
    std::vector<double> value_a, value_b;   // metres
    std::vector<int> leaf, group;
    std::vector<double> group_cap;          // +inf: none
    std::vector<double> column_cap;         // +inf: none
    mechanics::Vec2 cop = mechanics::Vec2::Zero();
  };
  Relaxation relaxation(const mechanics::OuterSet& set, double rho_a, double rho_b, double omega, BoundSide side);

 private:
  using Column = OuterColumn;
  // The relaxation's set-up for [rho_a, rho_b], the warm start reset when the set changes.
  void prepare(const mechanics::OuterSet& set, double rho_a, double rho_b);
  // One end problem's warm start: its LP and the last multipliers of its
  // CoP rows (its fills are in the side's FillPool).
  struct EndState {
    ThreeRowSimplex lp;
    double lx = 0.0, ly = 0.0;
    double best_lx = 0.0, best_ly = 0.0;  // the multipliers of the last certificate (uncapped)
    std::vector<double> best_group_max;   // there, each group's largest v - lambda . y (uncapped)
    std::vector<int> support_leaves;      // the leaves of the last restricted LP's solution (uncapped)
    bool priced = false;                  // the last certificate priced this end
    KnapsackPricer::Threshold threshold[2];  // capped: where its fills split (constant, sine builds)
  };
  // Upper bound on the end problem's max (scaled), from columns' values `v`.
  double end_certificate(const std::vector<double>& v, EndState& end, std::vector<Fill>& pool, bool& empty,
                         double& primal);
  // The LP over every column with its own cap u_k (a relaxation of the group
  // rows). When Optimal: lx, ly its CoP multipliers (scaled), value its optimum.
  ThreeRowSimplex::Status solve_every_column(const std::vector<double>& v, double& lx, double& ly, double& value);
  // The fraction class: Dantzig-Wolfe over the knapsack fills (see the .cpp).
  double capped_certificate(const std::vector<double>& v, EndState& end, std::vector<Fill>& pool, bool& empty,
                            double& primal);
  // lambda . c + K(lambda) for the columns just built (the pricer, knapsack_pricer.h).
  double price(const std::vector<double>& v, double lx, double ly) {
    return pricer_.price(rel_.columns(), v, lx, ly, rel_.cop_x(), rel_.cop_y());
  }
  Certificate evaluate_scaled(double w, BoundSide side);
  // The certificate of the columns just built (both ends when the cell has width).
  Certificate certify_columns(BoundSide side);
  // The certificate of 6 at scaled nu: upper bound on max H (upper) or on max -H.
  Certificate evaluate_sine(double nu, BoundSide side);
  // Bracketed search of 6 for one side on [-numax, 0] (scaled).
  // target: scaled, NaN for none (solve_sine's targets).
  double search_sine(BoundSide side, double numax, double target, int& evaluations, BoundStatus& status,
                     std::string& message);
  double search(BoundSide side, double start_scaled, int& evaluations, BoundStatus& status, std::string& message);

  // The solver's state in three parts (as Pinocchio keeps a Model apart
  // from its Data): what a call sets up, the scratch of one evaluation, and
  // the warm start carried from call to call.
  OuterOptions options_;

  // Set up per call: the relaxation (its cell, leaves and columns; the
  // quadtree nodes are its cache for the current rho cell) and how the
  // searches use it.
  OuterRelaxation rel_;
  // Searches only need the certificate's sign: the rounds of 3 stop once the
  // certificate is negative (a proof) or the restricted value is >= 0 (no
  // certificate can be negative), and end b is skipped when end a is unproven.
  // Used for the fraction class (Dantzig-Wolfe rounds are most of its cost,
  // and stopping them early saves about a third of its sweep); for the others the
  // cruder values cost the regula falsi more evaluations than they save. The
  // searches interpolate the certificate itself (the best estimate measured:
  // the restricted value, alone or averaged with it, took 5% more evaluations).
  bool sign_only_ = false;

  // Scratch of one evaluation: the pricer, the restricted LPs' and the
  // master's arrays.
  KnapsackPricer pricer_;
  std::vector<double> px_, py_, cap_, cost_, rx_, ry_, rcap_, rcost_;
  std::vector<int> rmap_, order_;
  std::vector<double> used_, mx_, my_, mcost_, minf_;
  std::vector<double> dense_;   // compact()'s scratch, all zero between calls
  size_t record_capacity_ = 0;  // the largest fill recorded so far (entries): a reserve hint

  // The warm start, carried between calls on the same OuterSet (reset when
  // the set changes): each end problem's LP and multipliers, each side's
  // fills. It only decides where a search for a certificate starts, so
  // results are deterministic for a given call order.
  const mechanics::OuterSet* warm_set_ = nullptr;
  EndState upper_[2], lower_[2];  // ends a and b of each side
  FillPool pools_[2];             // the fills of each side (0 lower, 1 upper)
  // Uncapped classes: the leaves of the last build whose columns attain the
  // certificate's maximum (within kHotMargin) at either end's multipliers.
  std::vector<int> hot_;
  void collect_hot_leaves(BoundSide side);
  // solve() refines guided (options_.guided_refinement); certificate() and
  // relaxation() take every leaf the rule allows.
  bool guided_ = false;
  double slope_[2] = {0.0, 0.0};
  // Sine searches (6): each side's last root (scaled nu; 0: none) and how far
  // it moved from the one before (the next search's first step).
  struct SineMemory {
    double root = 0.0, step = 0.0;
  };
  SineMemory sine_memory_[2];  // d certificate / d omega (scaled) at each side's last root; 0: none
};

}  // namespace pullbounds::solve
