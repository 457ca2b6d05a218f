#include "outer/outer_reference.h"

#include "lp/exact_lp.h"

#include <cmath>
#include <limits>
#include <map>

namespace pullbounds::solve {

namespace {
// As in reference_solver.cpp: data rounded to multiples of 2^-40 keep the
// exact LP's numbers short. Positions are in metres (|y| < 100); moments are
// divided by the leaf scale first.
constexpr double kLpQuantum = 0x1.0p-40;
double snap(double v) { return std::nearbyint(v / kLpQuantum) * kLpQuantum; }
}  // namespace

std::optional<double> outer_relaxed_optimum(const OuterSolver::Relaxation& r, BoundSide side, bool end_b) {
  const bool upper = side == BoundSide::Upper;
  const size_t n = r.position.size();
  if (n == 0) return std::nullopt;
  ExactLp lp;
  lp.columns = static_cast<int>(n);
  lp.cost.resize(n);
  lp.rows.resize(3);
  lp.rows[0].rhs = 1.0;
  // Positions relative to the CoP (rows: sum w (y - c) = 0), in a unit where
  // they are O(1).
  double scale = 0.0;
  for (const auto& y : r.position) scale = std::max(scale, (y - r.cop).norm());
  if (!(scale > 0.0)) scale = 1.0;
  std::map<int, size_t> group_row;
  for (size_t k = 0; k < n; ++k) {
    const int j = static_cast<int>(k);
    lp.rows[0].entries.push_back({j, 1.0});
    lp.rows[1].entries.push_back({j, snap((r.position[k].x() - r.cop.x()) / scale)});
    lp.rows[2].entries.push_back({j, snap((r.position[k].y() - r.cop.y()) / scale)});
    const int g = r.group[k];
    const double cap = r.group_cap[static_cast<size_t>(g)];
    if (std::isfinite(cap)) {  // sum_k u_k / column_cap_k <= 1, times the group's cap
      auto it = group_row.find(g);
      if (it == group_row.end()) {
        it = group_row.emplace(g, lp.rows.size()).first;
        lp.rows.push_back({{}, ExactLp::Relation::LessEqual, cap});
      }
      lp.rows[it->second].entries.push_back({j, cap / r.column_cap[k]});
    }
    const double v = (end_b ? r.value_b[k] : r.value_a[k]) / scale;
    lp.cost[k] = snap(upper ? -v : v);  // minimised
  }
  const std::optional<double> optimum = solve_exact_lp(lp);
  if (!optimum) return std::nullopt;
  const double objective = *optimum * scale;
  return upper ? -objective : objective;
}

OuterResult solve_outer_reference(const mechanics::OuterSet& set, double rho_a, double rho_b, double lo_start,
                                  double hi_start, const OuterReferenceOptions& options) {
  OuterResult result;
  OuterSolver relaxer(options.relaxation);
  bool empty = false;
  // f < 0 proves the end: the exact optimum over both ends has the right sign.
  auto f = [&](double omega, bool upper) {
    ++result.evaluations;
    const BoundSide side = upper ? BoundSide::Upper : BoundSide::Lower;
    const OuterSolver::Relaxation r = relaxer.relaxation(set, rho_a, rho_b, omega, side);
    double worst = -std::numeric_limits<double>::infinity();
    for (bool end_b : {false, true}) {
      if (end_b && rho_b == rho_a) break;
      const auto v = outer_relaxed_optimum(r, side, end_b);
      if (!v) {
        empty = true;
        return std::numeric_limits<double>::infinity();
      }
      worst = std::max(worst, upper ? *v : -*v);
    }
    return worst;
  };
  for (bool upper : {true, false}) {
    const double dir = upper ? 1.0 : -1.0;
    double u = upper ? hi_start : lo_start;
    double step = std::max(4.0 * options.tolerance, 1e-3 * std::abs(u));
    double p = u;
    bool found = f(p, upper) < 0.0;
    if (empty) {
      result.status = BoundStatus::InfeasibleClass;
      result.message = "the continuum class is empty (relaxed LP infeasible)";
      return result;
    }
    if (found) {  // walk inwards to an unproven point
      for (int k = 0; k < options.max_expansions; ++k, step *= 4.0) {
        u = p - dir * step;
        if (!(f(u, upper) < 0.0)) break;
        p = u;
      }
    } else {
      for (int k = 0; k < options.max_expansions && !found; ++k, step *= 4.0) {
        p = u + dir * step;
        found = f(p, upper) < 0.0;
        if (!found) u = p;
      }
      if (!found) {
        result.status = BoundStatus::Failed;
        result.message = "outer reference: no proven omega";
        return result;
      }
    }
    for (int k = 0; k < options.max_bisections && std::abs(p - u) > options.tolerance; ++k) {
      const double m = 0.5 * (u + p);
      if (f(m, upper) < 0.0) p = m;
      else u = m;
    }
    (upper ? result.outer_hi : result.outer_lo) = p;
  }
  return result;
}

}  // namespace pullbounds::solve
