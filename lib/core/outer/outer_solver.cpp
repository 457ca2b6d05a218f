#include "outer/outer_solver.h"
#include "geometry/outward_rounding.h"
#include "outer/outer_detail.h"
#include "pullbounds/angles.h"

#include "geometry/polygon.h"
#include "outer/cell_moment.h"
#include "mechanics/moment_curvature.h"
#include "mechanics/sin_range.h"
#include "pullbounds_internal/option_rules.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

// OuterSolver, the set-up, the evaluations at one omega and the root searches (outer/outer_solver.h
// has the mathematics).
namespace pullbounds::solve {
namespace {

// The upper end, then (when it succeeded) the lower one, by `end(side)`;
// false when a search did not end Ok (its status and message are the result's).
template <class End>
bool both_ends(const End& end, const BoundStatus& status, double& lo, double& hi) {
  hi = end(BoundSide::Upper);
  lo = status == BoundStatus::Ok ? end(BoundSide::Lower) : 0.0;
  return status == BoundStatus::Ok;
}

// Every value above lo and every value below hi is proven infeasible, so all
// are when lo > hi: the continuum class has no distribution with this CoP.
bool excludes_everything(double lo, double hi, const char* variable, BoundStatus& status, std::string& message) {
  if (!(lo > hi)) return false;
  status = BoundStatus::InfeasibleClass;
  message = std::string("the certificates exclude every ") + variable + ": the continuum class is empty at this CoP";
  return true;
}

}  // namespace

using namespace outer_detail;

std::vector<std::string> OuterOptions::validate() const {
  options::Rules r("OuterOptions");
  r.check(tolerance >= 1e-12 && tolerance <= 1.0, "tolerance", tolerance, "must be in [1e-12, 1] rad/m");
  r.check(max_evaluations >= 4 && max_evaluations <= 10000, "max_evaluations", max_evaluations, "must be in 4..10000");
  r.check(max_expansions >= 1 && max_expansions <= 200, "max_expansions", max_expansions, "must be in 1..200");
  r.check(max_refine_depth >= 0 && max_refine_depth <= 10, "max_refine_depth", max_refine_depth, "must be in 0..10");
  r.check(refine_share > 0.0 && refine_share <= 1e6, "refine_share", refine_share, "must be in (0, 1e6]");
  r.check(max_rounds >= 0 && max_rounds <= 100, "max_rounds", max_rounds, "must be in 0..100");
  return r.take();
}

OuterSolver::OuterSolver(const OuterOptions& options) : options_(options) {
  if (const auto broken = options.validate(); !broken.empty()) throw std::invalid_argument(options::joined(broken));
}

void OuterSolver::prepare(const mechanics::OuterSet& set, double rho_a, double rho_b) {
  // The multipliers carry over between calls on the same set (neighbouring
  // rho have similar ones); they only choose where the search for a
  // certificate starts, so results stay deterministic for a given call order.
  if (warm_set_ != &set) {
    for (EndState* e : {&upper_[0], &upper_[1], &lower_[0], &lower_[1]}) *e = EndState{};
    pools_[0].clear();
    pools_[1].clear();
    slope_[0] = slope_[1] = 0.0;
    sine_memory_[0] = sine_memory_[1] = SineMemory{};
  }
  rel_.prepare(set, rho_a, rho_b, options_.refine_share, options_.max_refine_depth);
  warm_set_ = &set;
}

void OuterSolver::collect_hot_leaves(BoundSide side) {
  const EndState* ends = side == BoundSide::Upper ? upper_ : lower_;
  const std::vector<Column>& columns = rel_.columns();
  hot_.clear();
  for (int e = 0; e < 2; ++e) {
    if (!ends[e].priced) continue;
    // The leaves of the restricted LP's solution, and those with a column at
    // the certificate's maximum of v - lambda . y (outer_solver.h, 4).
    // Repeats are harmless: open_leaf() opens a node once.
    hot_.insert(hot_.end(), ends[e].support_leaves.begin(), ends[e].support_leaves.end());
    // Only the groups whose best column reaches the floor can hold one
    // (the pricer's per-group maxima at these multipliers, the same sums).
    const double lx = ends[e].best_lx, ly = ends[e].best_ly;
    const std::vector<double>& group_max = ends[e].best_group_max;
    const std::vector<double>& values = e ? rel_.values_b() : rel_.values_a();
    const std::vector<int>& group_ends = pricer_.group_ends();
    if (group_max.size() != group_ends.size()) continue;  // not priced on this build
    double top = -kInf;
    for (const double a : group_max) top = std::max(top, a);
    const double floor = top - kHotMargin * (1.0 + std::abs(top));
    for (size_t g = 0; g < group_max.size(); ++g) {
      if (!(group_max[g] >= floor)) continue;
      for (int k = g ? group_ends[g - 1] : 0; k < group_ends[g]; ++k) {
        const Column& col = columns[static_cast<size_t>(k)];
        if (values[static_cast<size_t>(k)] - lx * col.x - ly * col.y >= floor && (hot_.empty() || hot_.back() != col.leaf))
          hot_.push_back(col.leaf);
      }
    }
  }
}

OuterSolver::Certificate OuterSolver::evaluate_scaled(double w, BoundSide side) {
  if (!guided_) {  // every leaf the rule allows
    rel_.build_columns(w, side);
    pricer_.set_columns(rel_.columns(), rel_.set().capped(), rel_.affine_pinned());
    return certify_columns(side);
  }
  // Guided (4 in the header): split the leaves that decide the certificate,
  // where the rule allows, until none is left to split.
  EndState* ends = side == BoundSide::Upper ? upper_ : lower_;
  Certificate c;
  for (int round = 0;; ++round) {
    ends[0].priced = ends[1].priced = false;
    rel_.build_columns(w, side, true);
    pricer_.set_columns(rel_.columns(), rel_.set().capped(), rel_.affine_pinned());
    c = certify_columns(side);
    hot_.clear();
    if (!c.ok) break;
    collect_hot_leaves(side);
    bool opened = false;
    for (const int leaf : hot_) opened = rel_.open_leaf(leaf, side) || opened;
    if (!opened || round == kMaxGuidedRounds) break;
  }
  rel_.keep_paths_to(hot_, side);
  return c;
}

OuterSolver::Certificate OuterSolver::evaluate_sine(double nu, BoundSide side) {
  rel_.build_sine_columns(nu, side);
  pricer_.set_columns(rel_.columns(), rel_.set().capped(), rel_.affine_pinned());
  if (!rel_.sine_valid()) return Certificate{};  // ok = false: the search treats nu as unproven
  return certify_columns(side);
}

OuterSolver::Certificate OuterSolver::certify_columns(BoundSide side) {
  const bool upper = side == BoundSide::Upper;
  Certificate c;
  const int prices_before = pricer_.prices();
  double primal_a = -kInf, primal_b = -kInf;
  EndState* ends = upper ? upper_ : lower_;
  FillPool& pool = pools_[upper ? 1 : 0];
  if (rel_.set().capped()) pool.carry(rel_.leaf_layout(), rel_.columns().size(), rel_.set().size());
  double value = end_certificate(rel_.values_a(), ends[0], pool.fills(0), c.empty, primal_a);
  if (rel_.width() > 0.0 && !c.empty && !(sign_only_ && !(value < 0.0)))  // end a unproven: so is the max
    value = std::max(value, end_certificate(rel_.values_b(), ends[1], pool.fills(1), c.empty, primal_b));
  c.ok = std::isfinite(value) && !c.empty;
  c.value = value;  // max form: an upper bound on max of the (negated, for lower) moment
  c.primal = std::max(primal_a, primal_b);
  c.prices = pricer_.prices() - prices_before;
  return c;
}

OuterSolver::Certificate OuterSolver::certificate(const mechanics::OuterSet& set, double rho_a, double rho_b,
                                                  double omega, BoundSide side) {
  const bool upper = side == BoundSide::Upper;
  prepare(set, rho_a, rho_b);
  sign_only_ = false;  // the full certificate (tests compare it with the LP optimum)
  guided_ = false;     // of the relaxation with every leaf the rule allows, as relaxation() builds it
  const double scale = rel_.scale();
  Certificate c = evaluate_scaled(omega * scale, side);
  c.value *= upper ? scale : -scale;
  c.primal *= upper ? scale : -scale;
  return c;
}

OuterSolver::Relaxation OuterSolver::relaxation(const mechanics::OuterSet& set, double rho_a, double rho_b,
                                                double omega, BoundSide side) {
  const bool upper = side == BoundSide::Upper;
  prepare(set, rho_a, rho_b);
  const double scale = rel_.scale(), ca = rel_.cos_a(), sa = rel_.sin_a();
  rel_.build_columns(omega * scale, side);
  Relaxation r;
  const double sign = upper ? 1.0 : -1.0;
  for (const Column& c : rel_.columns()) {
    // Frame a back to the body: u = R_a^T x.
    const double ux = ca * c.x + sa * c.y, uy = -sa * c.x + ca * c.y;
    r.position.push_back(set.contact + mechanics::Vec2(ux, uy) * scale);
    const size_t k = r.leaf.size();
    r.value_a.push_back(sign * rel_.values_a()[k] * scale);
    r.value_b.push_back(sign * rel_.values_b()[k] * scale);
    r.leaf.push_back(c.leaf);
    r.group.push_back(c.cell);
    r.column_cap.push_back(c.cap);
  }
  r.group_cap = rel_.group_caps();
  r.cop = set.cop;
  return r;
}

double OuterSolver::search(BoundSide side, double start, int& evaluations, BoundStatus& status, std::string& message) {
  const bool upper = side == BoundSide::Upper;
  const double dir = upper ? 1.0 : -1.0;
  const double tol = options_.tolerance * rel_.scale();
  const int first_evaluation = evaluations;  // max_evaluations counts per end
  bool empty = false;
  // f < 0 proves the end (see 1 and 3 in the header); NaN = no certificate.
  auto f = [&](double w) {
    ++evaluations;
    const Certificate c = evaluate_scaled(w, side);
    empty = empty || c.empty;
    return c.ok ? c.value : std::numeric_limits<double>::quiet_NaN();
  };
  double& slope = slope_[upper ? 1 : 0];  // df/dw at the last root of this side (0: none yet)
  double step = std::max({4.0 * tol, 1e-3 * std::abs(start), 1e-4});
  double u = start, fu = f(u);  // unproven side
  double p = start, fp = fu;    // proven side
  if (empty) {
    status = BoundStatus::InfeasibleClass;
    message = "the continuum class is empty (relaxed LP infeasible)";
    return 0.0;
  }
  // A Newton step with the slope of the previous root of this side (the
  // relaxation changes little from one rho cell to the next), aimed just
  // past the predicted root: when it lands, two more evaluations close the
  // bracket. Only the first expansion step changes: any step is valid.
  if (std::isfinite(fu) && slope * dir < 0.0) {
    const double predicted = start - fu / slope + (fu < 0.0 ? -dir : dir) * 0.45 * tol;
    const double jump = std::abs(predicted - start);
    if (jump > 0.0 && jump < 0.25 * std::abs(start) + 1.0) step = std::max(0.9 * tol, jump);
  }
  // Expansion steps: expansion_step (outer_detail.h).
  bool found = fp < 0.0;
  if (found) {  // proven at the start: walk inwards to an unproven point
    for (int k = 0; k < options_.max_expansions; ++k) {
      u = p - dir * step;
      fu = f(u);
      if (!(fu < 0.0)) break;
      step = expansion_step(step, fp, fu, tol);
      p = u;
      fp = fu;
    }
    if (fu < 0.0) return p;
  } else {
    for (int k = 0; k < options_.max_expansions && !found; ++k) {
      p = u + dir * step;
      fp = f(p);
      if (fp < 0.0) found = true;
      else {
        step = expansion_step(step, fu, fp, tol);
        u = p;
        fu = fp;
      }
    }
    if (!found) {
      status = BoundStatus::Failed;
      message = std::string("outer ") + (upper ? "upper" : "lower") + " end: no certified omega within " +
                std::to_string(options_.max_expansions) + " expansions";
      return 0.0;
    }
  }
  return illinois(f, u, fu, p, fp, tol, options_.max_evaluations - (evaluations - first_evaluation), &slope);
}

OuterResult OuterSolver::solve(const mechanics::OuterSet& set, double rho_a, double rho_b, double lo_start,
                               double hi_start) {
  OuterResult r;
  if (!(std::isfinite(lo_start) && std::isfinite(hi_start) && lo_start <= hi_start))
    throw std::invalid_argument("OuterSolver: need finite lo_start <= hi_start");
  prepare(set, rho_a, rho_b);
  sign_only_ = set.capped();  // measured: halves the fraction class's time, costs the others 10%
  // Uncapped classes only: the fraction class's cost is its knapsacks, not
  // its leaves (measured guided, with the leaves of the fills of its best
  // certificate and its master's mix: 1,528 instead of 2,258 leaves per
  // evaluation, the same cells, and no faster for the extra rounds).
  guided_ = options_.guided_refinement && !set.capped();
  double lo = 0.0, hi = 0.0;
  const auto end = [&](BoundSide side) {
    return search(side, (side == BoundSide::Upper ? hi_start : lo_start) * rel_.scale(), r.evaluations, r.status,
                  r.message);
  };
  if (!both_ends(end, r.status, lo, hi)) return r;
  r.leaves = rel_.leaves();
  // The per-column-capped relaxation that decides emptiness directly can
  // miss an empty class; the certificates cannot.
  if (excludes_everything(lo, hi, "omega", r.status, r.message)) return r;
  r.outer_hi = hi / rel_.scale();
  r.outer_lo = lo / rel_.scale();
  return r;
}

double OuterSolver::search_sine(BoundSide side, double numax, double target, int& evaluations, BoundStatus& status,
                                std::string& message) {
  const bool upper = side == BoundSide::Upper;
  // The tolerance is on the bound nu sin(rho), rad/m: |sin| <= S on the cell.
  const double tol = options_.tolerance * rel_.scale() / std::max(rel_.sine().S, 1e-3);
  const int first_evaluation = evaluations;
  bool empty = false;
  auto f = [&](double nu) {
    ++evaluations;
    const Certificate c = evaluate_sine(nu, side);
    empty = empty || c.empty;
    return c.ok ? c.value : std::numeric_limits<double>::quiet_NaN();
  };
  auto report_empty = [&] {
    status = BoundStatus::InfeasibleClass;
    message = "the continuum class is empty (relaxed LP infeasible)";
    return 0.0;
  };
  // The bracket of 6: the proven end `a` (upper: nu = 0, where H = -d; lower:
  // the most negative nu that is valid for sure) and the unproven end `b`
  // (upper: -numax; lower: 0). Proven at b: the whole bracket is; unproven
  // at a (lower): the bisector bracket -numax bounds it.
  const double a = upper ? 0.0 : -std::min(numax, kSineSafeSpeed / std::max(rel_.sine().S * rel_.sine().r_max, 1e-300));
  const double b = upper ? -numax : 0.0;
  const double toward_b = b < a ? -1.0 : 1.0;
  auto proven_at_a = [&](double fa) {
    if (fa < 0.0) return true;
    if (upper && !empty) {
      status = BoundStatus::Failed;
      message = "outer sine cell: the upper side is not proven at nu = 0";
    }
    return false;
  };
  SineMemory& memory = sine_memory_[upper ? 1 : 0];
  double u = 0.0, fu = 0.0, p = 0.0, fp = 0.0;
  const bool targeted = std::isfinite(target) && target * toward_b > a * toward_b && target * toward_b < b * toward_b;
  if (targeted || (memory.root != 0.0 && memory.root * toward_b >= a * toward_b && memory.root * toward_b <= b * toward_b)) {
    // Start at the target or else at the last sine cell's root (neighbouring
    // cells' roots are close) and expand towards the bracket's ends: any
    // start is valid.
    const double x0 = targeted ? target : memory.root;
    const double f0 = f(x0);
    if (empty) return report_empty();
    // Not proven at the target: the root is beyond it, and the trivial end
    // (upper: nu = 0, where H = -d; lower: the bisector bracket) is returned.
    if (targeted && !(f0 < 0.0)) return upper ? 0.0 : -numax;
    double step = std::max(4.0 * tol, memory.step);

    if (f0 < 0.0) {
      p = x0;
      fp = f0;
      for (;;) {
        const double x = std::abs(b - p) <= step ? b : p + toward_b * step;
        const double fx = f(x);
        if (empty) return report_empty();
        if (!(fx < 0.0)) {
          u = x;
          fu = fx;
          break;
        }
        if (x == b) return b;  // proven on the whole bracket
        step = expansion_step(step, fp, fx, tol);
        p = x;
        fp = fx;
      }
    } else {
      u = x0;
      fu = f0;
      for (;;) {
        const double x = std::abs(a - u) <= step ? a : u - toward_b * step;
        const double fx = f(x);
        if (empty) return report_empty();
        if (fx < 0.0) {
          p = x;
          fp = fx;
          break;
        }
        if (x == a) {  // unproven at the proven end: upper, a failure; lower, the bracket
          proven_at_a(fx);
          return upper ? 0.0 : -numax;
        }
        step = expansion_step(step, fu, fx, tol);
        u = x;
        fu = fx;
      }
    }
  } else {
    p = a;
    fp = f(p);
    if (empty) return report_empty();
    if (!proven_at_a(fp)) return upper ? 0.0 : -numax;
    u = b;
    fu = f(u);
    if (empty) return report_empty();
    if (fu < 0.0) return b;  // proven on the whole bracket
  }
  const double root = illinois(f, u, fu, p, fp, tol, options_.max_evaluations - (evaluations - first_evaluation));
  if (empty) return report_empty();
  memory.step = 2.0 * std::abs(root - memory.root);
  memory.root = root;
  return root;
}

OuterSolver::SineResult OuterSolver::solve_sine(const mechanics::OuterSet& set, double rho_a, double rho_b,
                                                double max_speed, const OuterSineTargets& targets) {
  if (!(rho_b > rho_a) || !(rho_b - rho_a < 0.5 * kPi))
    throw std::invalid_argument("OuterSolver::solve_sine: need rho_a < rho_b < rho_a + pi/2");
  if (!(std::isnan(targets.nu_lo) || std::isfinite(targets.nu_lo)) || !(std::isnan(targets.nu_hi) || std::isfinite(targets.nu_hi)))
    throw std::invalid_argument("OuterSolver::solve_sine: targets must be finite or NaN");
  SineResult r;
  const double s_a = std::sin(rho_a), s_b = std::sin(rho_b);
  if (s_a * s_b < 0.0) return r;  // a zero of sin inside the cell
  prepare(set, rho_a, rho_b);
  const OuterRelaxation::SineCell cell = rel_.sine_cell(rho_a, rho_b);
  const double S = cell.S, d = cell.d, r_max = cell.r_max;
  r.speed = kInf;
  if (!(d > 0.0)) return r;
  const double numax = geometry::up(2.0 / d, geometry::kFewOps);  // the bisector bracket, rounded outwards
  r.speed = geometry::up(numax * S * r_max, geometry::kSums);
  if (!(r.speed < max_speed)) return r;
  r.applicable = true;
  sign_only_ = set.capped();
  double lo = 0.0, hi = 0.0;
  const double scale = rel_.scale();
  const auto end = [&](BoundSide side) {
    const double target = side == BoundSide::Upper ? targets.nu_hi : targets.nu_lo;
    return search_sine(side, numax, target * scale, r.evaluations, r.status, r.message);
  };
  if (!both_ends(end, r.status, lo, hi) || excludes_everything(lo, hi, "nu", r.status, r.message)) return r;
  r.nu_hi = hi / rel_.scale();
  r.nu_lo = lo / rel_.scale();
  return r;
}

}  // namespace pullbounds::solve
