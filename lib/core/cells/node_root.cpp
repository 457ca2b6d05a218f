#include "cells/node_root.h"

#include <algorithm>
#include <cmath>

namespace pullbounds::solve::cells_detail {

// Declared and documented in cells/node_root.h.
LevelRange level_range(double a, double b) {
  if (a < 0.0 && b < 0.0) return {0.0, 1.0};
  if (a >= 0.0 && b < 0.0) return {a / (a - b) + kAffineShrink, 1.0};  // t > a / (a - b); a - b >= |a|: no cancellation
  if (a < 0.0 && b >= 0.0) return {0.0, -a / (b - a) - kAffineShrink};  // t < -a / (b - a)
  return {2.0, -1.0};
}

AffineBound affine_majorant(double ra, double rb, const std::vector<double>& y, const std::vector<double>& A,
                            const std::vector<double>& B, double ymax, double cap) {
  const size_t n = y.size();
  std::vector<LevelRange> sets(n);
  std::vector<double> cuts{0.0, 1.0};
  for (size_t k = 0; k < n; ++k) sets[k] = level_range(A[k], B[k]);
  // Chain (levels ascending): a level holds where every level above it holds.
  for (size_t k = n; k-- > 1;) {
    sets[k - 1].lo = std::max(sets[k - 1].lo, sets[k].lo);
    sets[k - 1].hi = std::min(sets[k - 1].hi, sets[k].hi);
  }
  for (size_t k = 0; k < n; ++k)
    for (double t : {sets[k].lo, sets[k].hi})
      if (t > 0.0 && t < 1.0) cuts.push_back(t);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<double> u, v;  // constraint points: sin(rho) and the staircase value there
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double tl = cuts[i], tr = cuts[i + 1], mid = 0.5 * (tl + tr);
    double val = ymax;
    for (size_t k = 0; k < n; ++k)
      if (sets[k].lo <= mid && mid <= sets[k].hi) val = std::min(val, y[k]);
    for (double t : {tl, tr}) {
      u.push_back(std::sin(ra + t * (rb - ra)));
      v.push_back(val);
    }
  }
  const double um = std::sin(0.5 * (ra + rb)), u0 = std::sin(ra), u1 = std::sin(rb);
  AffineBound best{true, ymax, 0.0};  // the constant is always feasible
  double best_obj = ymax;
  for (size_t i = 0; i < u.size(); ++i)
    for (size_t j = i + 1; j < u.size(); ++j) {
      if (!(std::abs(u[j] - u[i]) > 1e-12 * (rb - ra))) continue;
      const double q1 = (v[j] - v[i]) / (u[j] - u[i]), q0 = v[i] - q1 * u[i];
      double worst = 0.0;
      for (size_t m = 0; m < u.size(); ++m) worst = std::max(worst, v[m] - (q0 + q1 * u[m]));
      const double obj = q0 + worst + q1 * um;
      // Not above `cap` at either end (the caller's bound on how far above the constant).
      if (!(q0 + worst + q1 * u0 <= cap && q0 + worst + q1 * u1 <= cap)) continue;
      if (obj < best_obj) {
        best_obj = obj;
        best = {true, q0 + worst, q1};
      }
    }
  // Round-off in evaluating q0 + q1 sin(rho) anywhere on the cell.
  best.q0 += 1e-12 * (1.0 + std::abs(best.q0) + std::abs(best.q1));
  return best;
}

RootOutcome outermost_root(NodeProblem& prob, ThreeRowSimplex& lp, NodeProblem::Side side,
                           const std::vector<Piece>& all, double lo, double hi, const RootSearch& search,
                           int& evals, double hint) {
  RootOutcome out;
  const bool upper = side == NodeProblem::Side::Upper;
  std::vector<Piece> pieces;
  for (const Piece& p : all) {
    const Piece c{std::max(p.lo, lo), std::min(p.hi, hi), p.cor};
    if (c.hi > c.lo) pieces.push_back(c);
  }
  const size_t m = pieces.size();
  for (size_t step = 0; step < m; ++step) {
    const Piece& pc = pieces[upper ? m - 1 - step : step];
    auto eval = [&](double w) { return prob.evaluate(lp, side, w, pc.cor); };
    const RootEval inner = eval(upper ? pc.lo : pc.hi);
    ++evals;
    if (!inner.ok) {
      out.status = inner.infeasible ? BoundStatus::InfeasibleClass : BoundStatus::Failed;
      out.message = inner.infeasible ? "no distribution of the class has this CoP" : "LP failed in a cell";
      return out;
    }
    if (upper ? inner.value < 0 : inner.value > 0) continue;  // no sign change on this piece
    // The root is in this piece. Newton from just inside the inner end (the
    // relaxed root sits O(delta^2) beyond it), the outer end's sign confirmed
    // only if the bracket shrinks onto it (then it is the root).
    RootSearch s = search;
    s.clamp_to_bracket = true;
    const double span = pc.hi - pc.lo;
    double guess = upper ? pc.lo + kGuessShare * span : pc.hi - kGuessShare * span;
    if (hint > pc.lo && hint < pc.hi) guess = hint;  // false for NaN
    return find_monotone_root(eval, upper ? RootEnd::Upper : RootEnd::Lower, pc.lo, pc.hi, upper, !upper, guess, s,
                              evals);
  }
  out.root = upper ? lo : hi;
  return out;
}

}  // namespace pullbounds::solve::cells_detail
