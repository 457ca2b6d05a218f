#include "solve/fast_solver.h"

#include "mechanics/moment.h"
#include "solve/cor_breakpoints.h"
#include "solve/monotone_root.h"
#include "lp/weak_dual_bound.h"
#include "pullbounds_internal/option_rules.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pullbounds::solve {

std::vector<std::string> FastOptions::validate() const {
  options::Rules r("FastOptions");
  r.check(tolerance >= 1e-14 && tolerance <= 1.0, "tolerance", tolerance, "must be in [1e-14, 1] rad/m");
  r.check(max_evaluations >= 1 && max_evaluations <= 100000, "max_evaluations", max_evaluations, "must be in 1..100000");
  r.check(max_bracket_expansions >= 0 && max_bracket_expansions <= 1000, "max_bracket_expansions",
          max_bracket_expansions, "must be in 0..1000");
  r.check(coarse_stride == 0 || (coarse_stride >= 2 && coarse_stride <= 64), "coarse_stride", coarse_stride,
          "must be 0 (off) or in 2..64");
  r.check(coarse_min_points >= 16 && coarse_min_points <= 100000000, "coarse_min_points", coarse_min_points,
          "must be in 16..1e8");
  r.check(cover_max_lps >= 1 && cover_max_lps <= 100000000, "cover_max_lps", cover_max_lps, "must be in 1..1e8");
  r.check(coarse_tolerance >= 1e-12 && coarse_tolerance <= 0.1, "coarse_tolerance", coarse_tolerance,
          "must be in [1e-12, 0.1] (relative to the bisector bracket)");
  return r.take();
}

namespace {
CoverOptions cover_options(const FastOptions& options) {
  if (const auto broken = options.validate(); !broken.empty()) throw std::invalid_argument(options::joined(broken));
  CoverOptions c;
  c.tolerance = options.tolerance;
  c.max_lps = options.cover_max_lps;
  c.max_root_evaluations = options.max_evaluations;
  return c;
}
}  // namespace

FastSolver::FastSolver(const FastOptions& options) : options_(options), cover_(cover_options(options)) {}
namespace {
// The moment pass over the support points (the hot loop, ~40% of a solve):
// one clone per vector width, picked at load time (ifunc). Bit-identical in
// every clone: the same IEEE operations per point (sqrt and division are
// correctly rounded at any width) and no fused multiply-add (this file is
// compiled with -ffp-contract=off).
__attribute__((target_clones("avx512f", "avx2", "default")))
void moment_pass(const double* x1, const double* x2, int n, double w, double sign, double* cost, double* dcost) {
  for (int j = 0; j < n; ++j) {  // vectorised (see mechanics::moment)
    const mechanics::MomentValue m = mechanics::moment(x1[j], x2[j], w);
    cost[j] = sign * m.g;
    dcost[j] = sign * m.dg;
  }
}
}  // namespace

double FastSolver::End::predict(double rho) const {
  if (seen == 0) return NAN;
  if (seen == 1 || rho_seen[0] == rho_seen[1]) return root_seen[0];
  return root_seen[0] + (root_seen[0] - root_seen[1]) * (rho - rho_seen[0]) / (rho_seen[0] - rho_seen[1]);
}

void FastSolver::End::record(double rho, double root) {
  rho_seen[1] = rho_seen[0];
  root_seen[1] = root_seen[0];
  rho_seen[0] = rho;
  root_seen[0] = root;
  seen = std::min(seen + 1, 2);
}

void FastSolver::Level::resize(size_t columns) {
  if (x.size() == columns) return;
  // A new size: the warm starts mean nothing. (A different set of the same
  // size keeps them: they are only starting points, every LP solve checks
  // its basis and every root search its bracket, and the caps, columns and
  // costs are rebuilt on every call.)
  lower = End{};
  upper = End{};
  x.assign(columns, 0.0);
  y.assign(columns, 0.0);
  cap.assign(columns, 0.0);
  cost.assign(columns, 0.0);
  dcost.assign(columns, 0.0);
}

double FastSolver::load_costs(Level& level, Which which, const FrameProblem& fp, double w) {
  std::vector<double>&x_ = level.x, &y_ = level.y, &cap_ = level.cap, &cost_ = level.cost, &dcost_ = level.dcost;
  const int n = fp.size();
  const double sign = which == Which::Lower ? 1.0 : -1.0;  // minimise sign * g
  moment_pass(fp.x1.data(), fp.x2.data(), n, w, sign, cost_.data(), dcost_.data());
  // The two COR columns (moments -|x_r| and +|x_r|) exist only while the COR is inside.
  return load_cor_columns(fp, w, sign, x_.data(), y_.data(), cap_.data(), cost_.data(), dcost_.data());
}

ThreeRowSimplex::Columns FastSolver::Level::columns(const FrameProblem& fp) const {
  ThreeRowSimplex::Columns cols{x.data(), y.data(), cap.data(), fp.size() + 2};
  // Every cap is the class's mass cap U (or 0 for an absent COR column).
  cols.caps = std::isfinite(fp.mass_cap) ? ThreeRowSimplex::Columns::Caps::Boxed : ThreeRowSimplex::Columns::Caps::Open;
  return cols;
}

FastSolver::Eval FastSolver::evaluate(Level& level, Which which, const FrameProblem& fp, double w, bool scan) {
  return solve_loaded(level, which, fp, load_costs(level, which, fp, w), scan);
}

bool FastSolver::scan_sign_proven(const Level& level, Which which, const FrameProblem& fp, double& value) const {
  // Candidate duals, nearest first, of each LP whose last solve ended at an
  // optimal basis: this end's scan LP at this level (the same breakpoint one
  // rho step ago, for a walking solver), the coarse level's scan LP (nearly
  // the same omega in this solve), this end's root LP.
  const End& end = level.end(which);
  Eigen::Vector3d candidates[3];
  int count = 0;
  auto add = [&](const ThreeRowSimplex& lp) {
    if (int basis[3]; lp.basis_columns(basis)) candidates[count++] = lp.duals();
  };
  add(end.scan_lp);
  if (&level == &fine_) add(coarse_.end(which).scan_lp);
  add(end.lp);
  const double sign = which == Which::Lower ? 1.0 : -1.0;
  const ThreeRowSimplex::Columns columns = level.columns(fp);
  const Eigen::Vector3d b(1.0, fp.cop_x1, fp.cop_x2);
  for (int k = 0; k < count; ++k) {
    const WeakDualBound bound = weak_dual_bound(columns, level.cost.data(), b, candidates[k]);
    if (bound.proves_positive()) {
      value = sign * bound.value;  // F's sign: min sign g > 0
      return true;
    }
  }
  return false;
}

FastSolver::Eval FastSolver::solve_loaded(Level& level, Which which, const FrameProblem& fp, double dxr, bool scan) {
  End& end = level.end(which);
  ThreeRowSimplex& lp = scan ? end.scan_lp : end.lp;
  const int n = fp.size();
  const double sign = which == Which::Lower ? 1.0 : -1.0;
  auto status =
      lp.solve(level.columns(fp), level.cost.data(), Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2), level.dcost.data());
  if (status == ThreeRowSimplex::Status::IterationLimit) {
    // A warm basis can lead the pivots into a nearly singular corner (a COR
    // column nearly collinear with the edge that holds the CoP): start again
    // from nothing, once.
    lp = ThreeRowSimplex{};
    status =
        lp.solve(level.columns(fp), level.cost.data(), Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2), level.dcost.data());
  }
  if (status == ThreeRowSimplex::Status::Infeasible) return {false, true, 0, 0};
  if (status != ThreeRowSimplex::Status::Optimal) return {false, false, 0, 0};
  // Moving COR columns: -pi . dA/dw p (their row-1 entry x_r moves with w).
  double d = lp.second_dot();
  if (dxr != 0.0) d -= lp.duals()[1] * dxr * (lp.value(n) + lp.value(n + 1));
  return {true, false, sign * lp.objective(), sign * d};
}

double FastSolver::find_root(Level& level, Which which, const FrameProblem& fp, double tolerance,
                             const std::vector<double>& jumps, double a, double b, bool a_known, bool b_known,
                             int& evaluations, BoundStatus& failure, std::string& message) {
  End& end = level.end(which);
  RootSearch search;
  search.jumps = jumps.data();
  search.jump_count = static_cast<int>(jumps.size());
  search.tolerance = tolerance * fp.scale;
  search.max_evaluations = options_.max_evaluations;
  search.max_bracket_expansions = options_.max_bracket_expansions;
  const double guess = end.guess * fp.scale;  // NaN: none
  auto eval = [&](double w) {
    const Eval e = evaluate(level, which, fp, w);
    return RootEval{e.ok, e.infeasible, e.value, e.derivative};
  };
  const RootOutcome r = find_monotone_root(eval, which == Which::Lower ? RootEnd::Lower : RootEnd::Upper, a, b,
                                           a_known, b_known, guess, search, evaluations);
  if (r.status != BoundStatus::Ok) {
    failure = r.status;
    message = r.message;
    return 0.0;
  }
  end.guess = r.midpoint / fp.scale;  // for a later search of this solve (COR pieces)
  return r.root;
}

double FastSolver::solve_end(Level& level, Which which, const FrameProblem& fp, double tolerance,
                             int& evaluations, int& certified, BoundStatus& failure, std::string& message) {
  const double wend = fp.bracket_end() * fp.scale;
  const double A = std::min(0.0, wend), B = std::max(0.0, wend);
  // Where F may jump (COR breakpoints, cor_breakpoints.h): no Newton step
  // crosses one.
  std::vector<double> bps = cor_breakpoints(fp, A / fp.scale, B / fp.scale);
  for (double& bp : bps) bp *= fp.scale;
  // F(0) = -c_x exactly (all g_i = -x1_i): the zero end is known analytically.
  double r = find_root(level, which, fp, tolerance, bps, A, B, A == 0.0, B == 0.0, evaluations, failure, message);
  if (failure != BoundStatus::Ok) return 0.0;
  // Outermost root over the monotone pieces between the breakpoints: scan
  // the pieces beyond r from the far end inwards.
  const double delta = kStraddleShare * tolerance * fp.scale;
  // A scan needs only F's sign: a weak-duality certificate of the sign that
  // moves the scan on (F < 0 for Upper, F > 0 for Lower) replaces its LP
  // where one of scan_sign_proven's duals gives it (see the header).
  auto value_at = [&](double w, double& v) {
    const double dxr = load_costs(level, which, fp, w);
    if (options_.scan_certificates && scan_sign_proven(level, which, fp, v)) {
      ++certified;
      return true;
    }
    const Eval e = solve_loaded(level, which, fp, dxr, /*scan=*/true);
    ++evaluations;
    if (!e.ok) {
      failure = BoundStatus::Failed;
      message = "LP failed while scanning COR pieces";
      return false;
    }
    v = e.value;
    return true;
  };
  if (which == Which::Upper) {
    for (size_t i = bps.size(); i-- > 0;) {
      if (bps[i] <= r) break;
      double v;
      if (!value_at(bps[i] + delta, v)) return 0.0;
      if (v < 0) continue;
      // The root lies in [bps[i], right]; right = the next breakpoint or B.
      const bool last = i + 1 == bps.size();
      const double right = last ? B : bps[i + 1] - delta;
      if (!last) {
        double vr;
        if (!value_at(right, vr)) return 0.0;
        if (vr >= 0) return bps[i + 1] + delta;  // F jumps down at the next breakpoint
      }
      return find_root(level, which, fp, tolerance, bps, bps[i] + delta, right, true, true, evaluations, failure,
                       message);
    }
  } else {
    for (size_t i = 0; i < bps.size(); ++i) {
      if (bps[i] >= r) break;
      double v;
      if (!value_at(bps[i] - delta, v)) return 0.0;
      if (v > 0) continue;
      const bool first = i == 0;
      const double left = first ? A : bps[i - 1] + delta;
      if (!first) {
        double vl;
        if (!value_at(left, vl)) return 0.0;
        if (vl <= 0) return bps[i - 1] - delta;
      }
      return find_root(level, which, fp, tolerance, bps, left, bps[i] - delta, true, true, evaluations, failure,
                       message);
    }
  }
  return r;
}

void FastSolver::seed_from_coarse(const FrameProblem& fp, double rho, int& evaluations, int& certified) {
  const int n = fp.size(), stride = options_.coarse_stride;
  FrameProblem coarse = fp;
  coarse.x1.clear();
  coarse.x2.clear();
  for (int j = 0; j < n; j += stride) {
    coarse.x1.push_back(fp.x1[j]);
    coarse.x2.push_back(fp.x2[j]);
  }
  const int nc = coarse.size();
  // The same total capacity: nc caps of U n / nc hold what n caps of U held.
  if (std::isfinite(fp.mass_cap)) coarse.mass_cap = fp.mass_cap * n / nc;
  coarse_.resize(static_cast<size_t>(nc + 2));
  std::fill(coarse_.cap.begin(), coarse_.cap.end(), coarse.mass_cap);
  std::copy(coarse.x1.begin(), coarse.x1.end(), coarse_.x.begin());
  std::copy(coarse.x2.begin(), coarse.x2.end(), coarse_.y.begin());
  const double tolerance = options_.coarse_tolerance * std::abs(fp.bracket_end());
  for (const Which which : {Which::Lower, Which::Upper}) {
    End& fine_end = fine_.end(which);
    End& coarse_end = coarse_.end(which);
    if (fine_end.seen > 0) continue;  // a previous solve's root is the better start
    BoundStatus failure = BoundStatus::Ok;
    std::string message;
    coarse_end.guess = coarse_end.predict(rho);
    const double root = solve_end(coarse_, which, coarse, tolerance, evaluations, certified, failure, message);
    int basis[3];
    if (failure != BoundStatus::Ok || !coarse_end.lp.basis_columns(basis)) continue;  // the fine search starts cold
    coarse_end.record(rho, root / fp.scale);
    for (int& j : basis) j = j < nc ? j * stride : n + (j - nc);  // coarse column j is fine column j * stride
    fine_end.lp.seed_basis(n + 2, basis);
    fine_end.guess = root / fp.scale;
  }
}

BoundResult FastSolver::solve(const mechanics::SupportSet& set, double rho) {
  const size_t n = set.points.size() + 2;
  fine_.resize(n);
  std::fill(fine_.cap.begin(), fine_.cap.end(), set.mass_cap);
  const FrameProblem fp = make_frame_problem(set, rho);
  std::copy(fp.x1.begin(), fp.x1.end(), fine_.x.begin());
  std::copy(fp.x2.begin(), fp.x2.end(), fine_.y.begin());
  BoundResult result;
  if (fp.cop_x1 == 0.0) {
    // CoP on the pull line: Omega = {0} when the class is non-empty.
    const Eval e = evaluate(fine_, Which::Lower, fp, 0.0);
    result.evaluations = 1;
    if (!e.ok) {
      result.status = e.infeasible ? BoundStatus::InfeasibleClass : BoundStatus::Failed;
      result.message = e.infeasible ? "no distribution of class " + set.bound_class.to_string() +
                                          " has this CoP"
                                    : "LP iteration limit reached";
    }
    return result;
  }
  fine_.lower.guess = fine_.lower.predict(rho);
  fine_.upper.guess = fine_.upper.predict(rho);
  // Only for an end that has no previous solve to start from (a walking
  // solver skips the subsample's set-up after its first solve).
  if (options_.coarse_stride > 0 && fp.size() >= options_.coarse_min_points &&
      (fine_.lower.seen == 0 || fine_.upper.seen == 0))
    seed_from_coarse(fp, rho, result.coarse_evaluations, result.certified_scans);
  BoundStatus failure = BoundStatus::Ok;
  // Each end: the monotone search, then the covering proof beyond it (which
  // may move it outwards); the proven end is what the next solve extrapolates from.
  auto proven_end = [&](Which which) {
    double w = solve_end(fine_, which, fp, options_.tolerance, result.evaluations, result.certified_scans, failure,
                         result.message);
    if (failure != BoundStatus::Ok) return 0.0;
    End& end = fine_.end(which);
    if (options_.cover) {
      int basis[3];
      const Eigen::Vector3d duals = end.lp.duals();
      const bool have = end.lp.basis_columns(basis);
      const CoverResult c = cover_.cover(fp, which == Which::Lower ? RootEnd::Lower : RootEnd::Upper, w / fp.scale,
                                         have ? &duals : nullptr, &end.lp);
      result.cover_lps += c.lps;
      result.cover_certified += c.certified;
      result.cover_moves += c.moves;
      if (!c.ok) {
        failure = BoundStatus::Failed;
        result.message = c.message;
        return 0.0;
      }
      result.proven = result.proven && c.proven;
      w = c.end * fp.scale;
    }
    end.record(rho, w / fp.scale);
    return w;
  };
  const double lo = proven_end(Which::Lower);
  double hi = 0.0;
  if (failure == BoundStatus::Ok) hi = proven_end(Which::Upper);
  if (failure != BoundStatus::Ok) {
    result.status = failure;
    if (failure == BoundStatus::InfeasibleClass)
      result.message = "no distribution of class " + set.bound_class.to_string() + " has this CoP";
    return result;
  }
  result.omega_lo = lo / fp.scale;
  result.omega_hi = hi / fp.scale;
  return result;
}

}  // namespace pullbounds::solve
