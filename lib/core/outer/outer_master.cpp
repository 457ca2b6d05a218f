#include "outer/outer_solver.h"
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

// OuterSolver, the certificates: the column-generation master (Dantzig-Wolfe over the caps) and the
// every-column relaxation (outer/outer_solver.h has the mathematics; the fill pools are fill_pool.h).
namespace pullbounds::solve {
using namespace outer_detail;

double OuterSolver::end_certificate(const std::vector<double>& v, EndState& end, std::vector<Fill>& pool, bool& empty,
                                    double& primal) {
  const std::vector<Column>& columns = rel_.columns();
  const std::vector<double>& group_caps = rel_.group_caps();
  const Eigen::Vector3d b(1.0, rel_.cop_x(), rel_.cop_y());
  const size_t groups = group_caps.size();
  double best = kInf;
  // Column generation: each round's restricted LP holds, per group, the best
  // column under the current lambda, plus the columns the previous round's
  // solution used elsewhere in their group (capped at their weight, the main
  // column at the rest of the group's cap). The previous solution stays
  // feasible, so the restricted value (a lower bound) never falls; any lambda
  // gives a certificate (an upper bound), and the rounds stop when they meet.
  if (rel_.set().capped()) return capped_certificate(v, end, pool, empty, primal);
  std::vector<std::pair<int, double>> kept;  // (column, weight) of the last solution
  end.priced = true;
  end.support_leaves.clear();
  for (int round = 0; round <= options_.max_rounds; ++round) {
    const double priced = price(v, end.lx, end.ly);
    if (priced < best) {
      best = priced;
      end.best_lx = end.lx;
      end.best_ly = end.ly;
      end.best_group_max = pricer_.group_best();
    }
    if (best - primal <= kOuterRoundoff * 16.0 || round == options_.max_rounds) break;
    if (sign_only_ && (best < 0.0 || primal >= 0.0)) break;  // the sign is decided
    // The groups: every one, or (after the first round, kRestrictedGroups
    // and more groups) those whose best column is among the kRestrictedGroups
    // best under lambda and those of the last solution: the certificate
    // prices every column, so the rounds still end where they meet. The last
    // basis, carried by column (rmap_ still names the last solve's), seeds
    // the solve.
    int seed[3] = {-1, -1, -1};
    const bool restrict = !kept.empty() && groups > 2 * kRestrictedGroups && end.lp.basis_columns(seed);
    if (restrict)
      for (int& j : seed) j = rmap_[static_cast<size_t>(j)];
    rx_.clear();
    ry_.clear();
    rcap_.clear();
    rcost_.clear();
    rmap_.clear();
    used_.assign(groups, 0.0);
    for (const auto& [k, w] : kept)
      if (pricer_.chosen()[static_cast<size_t>(columns[static_cast<size_t>(k)].cell)] != k)
        used_[static_cast<size_t>(columns[static_cast<size_t>(k)].cell)] += w;
    auto add = [&](int k, double cap) {
      rx_.push_back(columns[static_cast<size_t>(k)].x);
      ry_.push_back(columns[static_cast<size_t>(k)].y);
      rcap_.push_back(cap);
      rcost_.push_back(-v[static_cast<size_t>(k)]);
      rmap_.push_back(k);
    };
    if (restrict) {
      const std::vector<double>& gb = pricer_.group_best();
      order_.resize(groups);
      for (size_t g = 0; g < groups; ++g) order_[g] = static_cast<int>(g);
      const auto top = order_.begin() + kRestrictedGroups;
      std::nth_element(order_.begin(), top, order_.end(), [&gb](int a, int c) {
        const double x = gb[static_cast<size_t>(a)], y = gb[static_cast<size_t>(c)];
        return x != y ? x > y : a < c;
      });
      order_.resize(kRestrictedGroups);
      for (const auto& [k, w] : kept) order_.push_back(columns[static_cast<size_t>(k)].cell);
      std::sort(order_.begin(), order_.end());
      order_.erase(std::unique(order_.begin(), order_.end()), order_.end());
      for (const int g : order_)
        add(pricer_.chosen()[static_cast<size_t>(g)], std::max(0.0, group_caps[static_cast<size_t>(g)] - used_[static_cast<size_t>(g)]));
    } else {
      for (size_t g = 0; g < groups; ++g) add(pricer_.chosen()[g], std::max(0.0, group_caps[g] - used_[g]));
    }
    for (const auto& [k, w] : kept)
      if (pricer_.chosen()[static_cast<size_t>(columns[static_cast<size_t>(k)].cell)] != k)
        add(k, std::isfinite(group_caps[static_cast<size_t>(columns[static_cast<size_t>(k)].cell)]) ? w : kInf);
    if (restrict) {
      int basis[3];
      bool found = true;
      for (int i = 0; i < 3 && found; ++i) {
        const auto at = std::find(rmap_.begin(), rmap_.end(), seed[i]);
        found = at != rmap_.end();
        basis[i] = static_cast<int>(at - rmap_.begin());
      }
      if (found) end.lp.seed_basis(static_cast<int>(rx_.size()), basis);
    }
    const auto s = end.lp.solve({rx_.data(), ry_.data(), rcap_.data(), static_cast<int>(rx_.size())}, rcost_.data(), b);
    if (s == ThreeRowSimplex::Status::Optimal) {
      primal = std::max(primal, -end.lp.objective());
      const Eigen::Vector3d pi = end.lp.duals();
      end.lx = -pi[1];
      end.ly = -pi[2];
      kept.clear();
      for (const auto& e : end.lp.support()) kept.emplace_back(rmap_[static_cast<size_t>(e.column)], e.value);
      end.support_leaves.clear();
      for (const auto& [k, w] : kept)
        if (w > 0.0) end.support_leaves.push_back(columns[static_cast<size_t>(k)].leaf);
      continue;
    }
    // One column per cell is too few (a CoP near the class's limit).
    double value = 0.0;
    const auto fs = solve_every_column(v, end.lx, end.ly, value);
    if (fs == ThreeRowSimplex::Status::Infeasible) {
      empty = true;
      return kInf;
    }
    if (fs != ThreeRowSimplex::Status::Optimal) break;
    primal = std::max(primal, value);  // uncapped (capped classes returned above): the relaxation itself
  }
  return best;
}

ThreeRowSimplex::Status OuterSolver::solve_every_column(const std::vector<double>& v, double& lx, double& ly,
                                                        double& value) {
  const std::vector<Column>& columns = rel_.columns();
  // Every column, each capped by its own u_k alone (group rows dropped: a
  // relaxation): infeasible proves the continuum class empty; else its
  // duals are a lambda to start from.
  const size_t m = columns.size();
  px_.resize(m);
  py_.resize(m);
  cap_.resize(m);
  cost_.resize(m);
  for (size_t k = 0; k < m; ++k) {
    px_[k] = columns[k].x;
    py_[k] = columns[k].y;
    cap_[k] = columns[k].cap;
    cost_[k] = -v[k];
  }
  ThreeRowSimplex lp;
  const auto status = lp.solve({px_.data(), py_.data(), cap_.data(), static_cast<int>(m)}, cost_.data(),
                               Eigen::Vector3d(1.0, rel_.cop_x(), rel_.cop_y()));
  if (status == ThreeRowSimplex::Status::Optimal) {
    const Eigen::Vector3d pi = lp.duals();
    lx = -pi[1];
    ly = -pi[2];
    value = -lp.objective();
  }
  return status;
}

double OuterSolver::capped_certificate(const std::vector<double>& v, EndState& end, std::vector<Fill>& pool,
                                       bool& empty, double& primal) {
  const std::vector<Column>& columns = rel_.columns();
  // Dantzig-Wolfe on the group caps. Without the CoP rows the feasible set
  // {w >= 0, sum w = 1, group sums <= caps} has the greedy knapsack fills as
  // its extreme points; the master LP mixes the fills found so far (columns
  // (1, CoP of the fill), value of the fill: three rows, uncapped), its CoP
  // duals price the next fill (price()), which is also the certificate of
  // that lambda. Master value: a lower bound; certificate: an upper bound.
  const Eigen::Vector3d b(1.0, rel_.cop_x(), rel_.cop_y());
  double best = kInf;
  mx_.clear();
  my_.clear();
  mcost_.clear();
  pricer_.set_values(v);
  // The pricer starts near this problem's last split (sine builds split
  // elsewhere: their own memory).
  pricer_.remember_threshold_in(&end.threshold[rel_.sine_build() ? 1 : 0]);
  struct Forget {
    KnapsackPricer& pricer;
    ~Forget() { pricer.remember_threshold_in(nullptr); }
  } forget{pricer_};
  std::vector<Fill> fills;  // the master's columns, in the order of mx_, my_, mcost_
  // A fill equal to a column the master has already adds nothing but a
  // degenerate tie (many equal and clustered columns can make the master's
  // simplex cycle): it is dropped.
  auto known_column = [&](double x, double y, double cost) {
    for (size_t j = 0; j < mx_.size(); ++j)
      if (mx_[j] == x && my_[j] == y && mcost_[j] == cost) return true;
    return false;
  };
  auto add_fill = [&](double lx, double ly) {
    fills.emplace_back();
    fills.back().weights.reserve(record_capacity_);  // fills of one set are of similar size
    pricer_.record_into(&fills.back().weights);
    best = std::min(best, price(v, lx, ly));
    pricer_.record_into(nullptr);
    record_capacity_ = std::max(record_capacity_, fills.back().weights.size());
    if (known_column(pricer_.solution_x(), pricer_.solution_y(), -pricer_.solution_value())) {
      fills.pop_back();
      return;
    }
    mx_.push_back(pricer_.solution_x());
    my_.push_back(pricer_.solution_y());
    mcost_.push_back(-pricer_.solution_value());
  };
  // Seeds: none and steep multipliers in eight directions (fills pushed to
  // the region's extremes, so that the CoP is surrounded).
  auto add_seeds = [&] {
    add_fill(0.0, 0.0);
    for (int k = 0; k < 8; ++k) add_fill(1e3 * std::cos(k * kPi / 4), 1e3 * std::sin(k * kPi / 4));
  };
  // The last multipliers first: a search needing only the sign stops at the
  // first negative certificate (most often this one: neighbouring omegas
  // share them).
  add_fill(end.lx, end.ly);
  if (sign_only_ && best < 0.0) return best;
  // The previous evaluation's fills, valued at v: certify_columns() has
  // carried the pool onto these columns (FillPool::carry), so they are
  // feasible points here too, and a master over them starts at (a lower
  // bound near) the optimum instead of at the seeds. Without a pool, or when
  // the pool's CoPs do not surround the CoP, the seeds.
  const bool pooled = !pool.empty();
  for (Fill& f : pool) {
    double value = 0.0, x = 0.0, y = 0.0;
    for (const auto& [k, w] : f.weights) {
      const Column& c = columns[static_cast<size_t>(k)];
      value += w * v[static_cast<size_t>(k)];
      x += w * c.x;
      y += w * c.y;
    }
    if (known_column(x, y, -value)) continue;
    mx_.push_back(x);
    my_.push_back(y);
    mcost_.push_back(-value);
    fills.push_back(std::move(f));
  }
  pool.clear();
  const size_t pool_end = fills.size();  // fills [1, pool_end) came from the pool
  // The fills price() records from here on are compacted when kept (the
  // first one, of the last multipliers, is kept as recorded: its entries
  // may repeat a column, which every reader sums).
  size_t first_new = pool_end;
  bool seeded = !pooled, fell_back = false, pool_dropped = false;
  std::vector<int> support;  // the last optimal master's fills
  if (!pooled) add_seeds();
  if (!(sign_only_ && best < 0.0)) {
    for (int round = 0; round < options_.max_rounds * 3; ++round) {
      minf_.assign(mx_.size(), kInf);
      ThreeRowSimplex master;
      const auto s = master.solve({mx_.data(), my_.data(), minf_.data(), static_cast<int>(mx_.size())}, mcost_.data(), b);
      if (s != ThreeRowSimplex::Status::Optimal) {
        if (!seeded) {  // the pool does not surround the CoP: the seeds
          seeded = true;
          add_seeds();
          if (sign_only_ && best < 0.0) break;
          continue;
        }
        if (s == ThreeRowSimplex::Status::IterationLimit && pooled && !pool_dropped) {
          // The master did not converge (near-equal fills: ill-conditioned
          // bases); start it again without the pool, as without one.
          pool_dropped = true;
          const auto from = static_cast<long>(1), to = static_cast<long>(pool_end);
          fills.erase(fills.begin() + from, fills.begin() + to);
          mx_.erase(mx_.begin() + from, mx_.begin() + to);
          my_.erase(my_.begin() + from, my_.begin() + to);
          mcost_.erase(mcost_.begin() + from, mcost_.begin() + to);
          support.clear();
          first_new = 1;
          continue;
        }
        // No mix of the seeds has the CoP. (The every-column value relaxes
        // the group rows: not attained, so not a primal value here.)
        double lx = 0.0, ly = 0.0, value = 0.0;
        const auto fs = solve_every_column(v, lx, ly, value);
        if (fs == ThreeRowSimplex::Status::Infeasible) {
          empty = true;
          return kInf;
        }
        if (fs != ThreeRowSimplex::Status::Optimal || fell_back) break;
        fell_back = true;
        add_fill(lx, ly);
        continue;
      }
      primal = std::max(primal, -master.objective());
      support.clear();
      for (const auto& e : master.support()) support.push_back(e.column);
      const Eigen::Vector3d pi = master.duals();
      end.lx = -pi[1];
      end.ly = -pi[2];
      add_fill(end.lx, end.ly);
      if (best - primal <= kFillGap) break;
      if (sign_only_ && (best < 0.0 || primal >= 0.0)) break;  // the sign is decided
    }
  }
  // The next pool: the last master's support (a mix of it has the CoP, so
  // the next master is usually feasible from the start: a rotation to the
  // next rho cell moves the CoP and the fills' CoPs together) and the most
  // recent fills.
  std::vector<char> keep(fills.size(), 0);
  size_t kept = 0;
  for (const int j : support) {
    if (!keep[static_cast<size_t>(j)]) ++kept;
    keep[static_cast<size_t>(j)] = 1;
  }
  for (size_t j = fills.size(); j-- > 0 && kept < kPoolFills;)
    if (!keep[j]) {
      keep[j] = 1;
      ++kept;
    }
  for (size_t j = 0; j < fills.size(); ++j) {
    if (!keep[j]) continue;
    if (j >= first_new) compact(fills[j], columns.size(), dense_);
    pool.push_back(std::move(fills[j]));
  }
  return best;
}

}  // namespace pullbounds::solve
