#include "solve/fast_solver.h"

#include "mechanics/moment.h"
#include "solve/cor_breakpoints.h"
#include "solve/monotone_root.h"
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
  return r.take();
}

FastSolver::FastSolver(const FastOptions& options) : options_(options) {
  if (const auto broken = options.validate(); !broken.empty()) throw std::invalid_argument(options::joined(broken));
}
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

FastSolver::Eval FastSolver::evaluate(End& end, Which which, const FrameProblem& fp,
                                      double w) {
  const int n = fp.size();
  const double sign = which == Which::Lower ? 1.0 : -1.0;  // minimise sign * g
  moment_pass(fp.x1.data(), fp.x2.data(), n, w, sign, cost_.data(), dcost_.data());
  // The two COR columns (moments -|x_r| and +|x_r|) exist only while the COR is inside.
  double dxr = 0.0;
  if (fp.cor_inside(w / fp.scale)) {
    const double xr = mechanics::rotation_centre(w);
    dxr = 1.0 / (w * w);
    const double dabs = -std::copysign(1.0, w) / (w * w);  // d|x_r|/dw
    for (int k = 0; k < 2; ++k) {
      const double s = k == 0 ? -1.0 : 1.0;
      x_[n + k] = xr;
      y_[n + k] = 0.0;
      cap_[n + k] = fp.mass_cap;
      cost_[n + k] = sign * s * std::abs(xr);
      dcost_[n + k] = sign * s * dabs;
    }
  } else {
    for (int k = 0; k < 2; ++k) {
      x_[n + k] = 0.0;
      y_[n + k] = 0.0;
      cap_[n + k] = 0.0;
      cost_[n + k] = 0.0;
      dcost_[n + k] = 0.0;
    }
  }
  const ThreeRowSimplex::Columns cols{x_.data(), y_.data(), cap_.data(), n + 2};
  const auto status = end.lp.solve(cols, cost_.data(), Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2));
  if (status == ThreeRowSimplex::Status::Infeasible) return {false, true, 0, 0};
  if (status != ThreeRowSimplex::Status::Optimal) return {false, false, 0, 0};
  double d = 0.0;
  const double pi1 = end.lp.duals()[1];
  for (const auto& e : end.lp.support()) {
    d += e.value * dcost_[e.column];
    if (e.column >= n) d -= e.value * pi1 * dxr;  // moving COR column: -pi . dA/dw p
  }
  return {true, false, sign * end.lp.objective(), sign * d};
}

double FastSolver::find_root(End& end, Which which, const FrameProblem& fp, double a, double b,
                             bool a_known, bool b_known, int& evaluations, BoundStatus& failure,
                             std::string& message) {
  RootSearch search;
  search.tolerance = options_.tolerance * fp.scale;
  search.max_evaluations = options_.max_evaluations;
  search.max_bracket_expansions = options_.max_bracket_expansions;
  const double guess = end.has_root ? end.last_root * fp.scale : NAN;
  auto eval = [&](double w) {
    const Eval e = evaluate(end, which, fp, w);
    return RootEval{e.ok, e.infeasible, e.value, e.derivative};
  };
  const RootOutcome r = find_monotone_root(eval, which == Which::Lower ? RootEnd::Lower : RootEnd::Upper, a, b,
                                           a_known, b_known, guess, search, evaluations);
  if (r.status != BoundStatus::Ok) {
    failure = r.status;
    message = r.message;
    return 0.0;
  }
  end.last_root = r.midpoint / fp.scale;
  end.has_root = true;
  return r.root;
}

double FastSolver::solve_end(End& end, Which which, const FrameProblem& fp, int& evaluations,
                             BoundStatus& failure, std::string& message) {
  const double wend = fp.bracket_end() * fp.scale;
  const double A = std::min(0.0, wend), B = std::max(0.0, wend);
  // F(0) = -c_x exactly (all g_i = -x1_i): the zero end is known analytically.
  double r = find_root(end, which, fp, A, B, A == 0.0, B == 0.0, evaluations, failure, message);
  if (failure != BoundStatus::Ok) return 0.0;
  // Outermost root over the monotone pieces between COR breakpoints
  // (cor_breakpoints.h): scan the pieces beyond r from the far end inwards.
  std::vector<double> bps = cor_breakpoints(fp, A / fp.scale, B / fp.scale);
  for (double& bp : bps) bp *= fp.scale;
  const double delta = kStraddleShare * options_.tolerance * fp.scale;
  auto value_at = [&](double w, double& v) {
    const Eval e = evaluate(end, which, fp, w);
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
      return find_root(end, which, fp, bps[i] + delta, right, true, true, evaluations, failure, message);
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
      return find_root(end, which, fp, left, bps[i] - delta, true, true, evaluations, failure, message);
    }
  }
  return r;
}

BoundResult FastSolver::solve(const mechanics::SupportSet& set, double rho) {
  const size_t n = set.points.size() + 2;
  if (x_.size() != n) {
    // A new size: the warm starts mean nothing. (A different set of the same
    // size keeps them: they are only starting points, every LP solve checks
    // its basis and every root search its bracket, and the caps, columns and
    // costs below are rebuilt from `set` on every call.)
    lower_ = End{};
    upper_ = End{};
    x_.assign(n, 0.0);
    y_.assign(n, 0.0);
    cost_.assign(n, 0.0);
    dcost_.assign(n, 0.0);
  }
  cap_.assign(n, set.mass_cap);
  const FrameProblem fp = make_frame_problem(set, rho);
  std::copy(fp.x1.begin(), fp.x1.end(), x_.begin());
  std::copy(fp.x2.begin(), fp.x2.end(), y_.begin());
  BoundResult result;
  if (fp.cop_x1 == 0.0) {
    // CoP on the pull line: Omega = {0} when the class is non-empty.
    const Eval e = evaluate(lower_, Which::Lower, fp, 0.0);
    result.evaluations = 1;
    if (!e.ok) {
      result.status = e.infeasible ? BoundStatus::InfeasibleClass : BoundStatus::Failed;
      result.message = e.infeasible ? "no distribution of class " + set.bound_class.to_string() +
                                          " has this CoP"
                                    : "LP iteration limit reached";
    }
    return result;
  }
  BoundStatus failure = BoundStatus::Ok;
  const double lo = solve_end(lower_, Which::Lower, fp, result.evaluations, failure, result.message);
  double hi = 0.0;
  if (failure == BoundStatus::Ok)
    hi = solve_end(upper_, Which::Upper, fp, result.evaluations, failure, result.message);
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
