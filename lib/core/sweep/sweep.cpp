#include "sweep/sweep.h"

#include "parallel/parallel_for.h"
#include "cells/certify_grid.h"
#include "outer/outer_envelope.h"
#include "solve/fast_solver.h"
#include "solve/solve_bound.h"
#include "sweep/half_turn.h"

#include <omp.h>

#include <atomic>
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace pullbounds::sweep {

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(text);
    const std::string n = text.substr(slash + 1);
    s.count = std::stoi(n, &used);
    if (used != n.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard '" + text + "': expected k/n, e.g. 0/4");
  }
  if (s.count < 1 || s.count > 100000 || s.index < 0 || s.index >= s.count)
    throw std::invalid_argument("--shard '" + text + "': need 0 <= k < n <= 100000");
  return s;
}

std::vector<double> dense_grid(const std::vector<double>& samples, int factor) {
  std::vector<double> out;
  for (size_t i = 0; i + 1 < samples.size(); ++i)
    for (int q = 0; q < factor; ++q)
      out.push_back(q == 0 ? samples[i] : samples[i] + (samples[i + 1] - samples[i]) * q / factor);
  out.push_back(samples.back());
  return out;
}

void outer_task(const mechanics::OuterSet& set, const std::vector<double>& samples, const std::vector<double>& rho_dense,
                int factor, TaskResult& r) {
  const size_t cells = samples.size() - 1;
  std::vector<double> lo(cells, 0.0), hi(cells, 0.0);
  for (size_t c = 0; c < cells; ++c) {
    double l = INFINITY, h = -INFINITY;
    for (size_t j = c * static_cast<size_t>(factor); j <= (c + 1) * static_cast<size_t>(factor) && j < rho_dense.size(); ++j)
      if (r.status[j] == BoundStatus::Ok) {
        l = std::min(l, r.omega_lo[j]);
        h = std::max(h, r.omega_hi[j]);
      }
    if (l <= h) {
      lo[c] = l;
      hi[c] = h;
    }
  }
  solve::OuterOptions options;
  options.tolerance = kTableOuterTolerance;
  solve::OuterCells oc = solve::outer_cells(set, samples, lo, hi, options);
  r.outer = std::move(oc.cells);
  r.outer_evaluations = oc.evaluations;
}

std::vector<TaskIndex> enumerate_tasks(const config::Config& config) {
  std::vector<TaskIndex> tasks;
  for (size_t o = 0; o < config.objects.size(); ++o)
    for (size_t k = 0; k < config.objects[o].contacts.size(); ++k)
      for (size_t c = 0; c < config.classes.size(); ++c) tasks.push_back({o, k, c});
  return tasks;
}

SweepResult run_sweep(const config::Config& config, const std::vector<model::ObjectModel>& models,
                      const Shard& shard, int threads, const Progress& progress, bool certify) {
  SweepResult result;
  result.check_factor = config.fit.check_factor;
  result.rho_dense = dense_grid(config.rho, config.fit.check_factor);
  result.shard = shard;
  const auto tasks = enumerate_tasks(config);
  result.tasks.resize(tasks.size());
  std::vector<size_t> mine;
  for (size_t t = 0; t < tasks.size(); ++t)
    if (static_cast<int>(t % static_cast<size_t>(shard.count)) == shard.index) mine.push_back(t);
  std::atomic<size_t> done{0};
  const long n_mine = static_cast<long>(mine.size());
  // The half turn (half_turn.h): with a symmetric grid, only rho in
  // [-pi, 0] are solved and certified, the rest mirrored.
  const size_t half = config.solver.half_turn ? half_turn_split(result.rho_dense) : 0;
  const size_t half_samples = half ? half_turn_split(config.rho) : 0;
  const bool mirror = half > 0 && half_samples > 0 && half == half_samples * static_cast<size_t>(config.fit.check_factor);
  const auto head = [](const auto& v, size_t k) {  // the first k entries of v
    return std::decay_t<decltype(v)>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k));
  };
  const std::vector<double> dense_first = head(result.rho_dense, mirror ? half + 1 : 0);
  const std::vector<double> samples_first = head(config.rho, mirror ? half_samples + 1 : 0);
  auto run_task = [&](size_t t) {
    const TaskIndex& ti = tasks[t];
    const auto set = models[ti.object].support_set(ti.contact, config.classes[ti.bound_class]);
    TaskResult& r = result.tasks[t];
    r.done = true;
    r.n_points = static_cast<int>(set.points.size());
    r.mass_cap = set.mass_cap;
    const size_t n = result.rho_dense.size();
    r.omega_lo.assign(n, 0.0);
    r.omega_hi.assign(n, 0.0);
    r.status.assign(n, BoundStatus::Ok);
    const size_t solved = mirror ? half + 1 : n;
    r.mirrored_rho = static_cast<long>(n - solved);
    solve::BoundSolver solver(config.solver.method, config.solver.tolerance);
    for (size_t j = 0; j < solved; ++j) {
      const solve::BoundResult b = solver.solve(set, result.rho_dense[j]);
      r.status[j] = b.status;
      r.evaluations += b.evaluations;
      r.cover_lps += b.cover_lps;
      r.unproven += b.proven ? 0 : 1;
      if (b.status == solve::BoundStatus::Ok) {
        r.omega_lo[j] = b.omega_lo;
        r.omega_hi[j] = b.omega_hi;
      }
    }
    if (mirror) mirror_point_values(half, r.omega_lo, r.omega_hi, r.status);
    if (certify) {
      const std::vector<double>& grid = mirror ? dense_first : result.rho_dense;
      const size_t k = grid.size();
      cells::GridCertificate cert = cells::certify_grid(set, grid, head(r.omega_lo, k), head(r.omega_hi, k),
                                                        head(r.status, k), config.solver.tolerance);
      r.cells = mirror ? mirror_cells(cert.cells, result.rho_dense, half) : std::move(cert.cells);
      r.cell_evaluations = cert.evaluations;
      r.cell_cover_lps = cert.cover_lps;
      r.cell_unproven = cert.unproven;
    }
    if (certify && config.fit.dominate == fit::Dominates::Outer) {
      const model::ObjectModel& m = models[ti.object];
      const mechanics::OuterSet outer = mechanics::make_outer_set(m.spec.outline, m.spec.grid_spacing, set.contact,
                                                                  set.cop, config.classes[ti.bound_class], m.spec.peshkin);
      if (mirror) {
        outer_task(outer, samples_first, dense_first, config.fit.check_factor, r);
        r.outer = mirror_cells(r.outer, config.rho, half_samples);
      } else {
        outer_task(outer, config.rho, result.rho_dense, config.fit.check_factor, r);
      }
    }
  };
  parallel::for_each_index(n_mine, threads, [&](long i) {
    run_task(mine[static_cast<size_t>(i)]);
    const size_t d = ++done;
    if (progress) {
#pragma omp critical(pullbounds_progress)
      progress(d, mine.size());
    }
  });
  return result;
}

void check_shard_set(const std::vector<Shard>& shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw std::invalid_argument("merge: no shard files given");
  if (names.size() != shards.size()) throw std::invalid_argument("merge: one name per shard expected");
  const int n = shards.front().count;
  std::vector<int> seen(static_cast<size_t>(n), -1);
  for (size_t i = 0; i < shards.size(); ++i) {
    const Shard& s = shards[i];
    if (s.count != n)
      throw std::invalid_argument(names[i] + " is shard " + s.to_string() + ", but " + names[0] + " is shard " +
                                  shards[0].to_string() + ": shards of runs with different shard counts");
    if (s.index < 0 || s.index >= n) throw std::invalid_argument(names[i] + ": shard " + s.to_string() + " is out of range");
    int& owner = seen[static_cast<size_t>(s.index)];
    if (owner >= 0)
      throw std::invalid_argument(names[i] + ": shard " + s.to_string() + " again, also in " +
                                  names[static_cast<size_t>(owner)]);
    owner = static_cast<int>(i);
  }
  for (int k = 0; k < n; ++k)
    if (seen[static_cast<size_t>(k)] < 0)
      throw std::invalid_argument("shard " + Shard{k, n}.to_string() + " is missing (have " +
                                  std::to_string(shards.size()) + " of " + std::to_string(n) + " files)");
}

SweepResult merge(const std::vector<SweepResult>& shards) {
  if (shards.empty()) throw std::invalid_argument("merge: no shard files given");
  SweepResult out = shards.front();
  out.shard = Shard{0, 1};
  std::vector<int> owner(out.tasks.size(), -1);
  for (size_t s = 0; s < shards.size(); ++s) {
    const auto& sh = shards[s];
    if (sh.rho_dense != out.rho_dense || sh.tasks.size() != out.tasks.size() || sh.check_factor != out.check_factor)
      throw std::invalid_argument("merge: shard " + sh.shard.to_string() + " has a different grid or task list");
    for (size_t t = 0; t < sh.tasks.size(); ++t) {
      if (!sh.tasks[t].done) continue;
      if (owner[t] >= 0) throw std::invalid_argument("merge: task " + std::to_string(t) + " appears in two shards");
      owner[t] = static_cast<int>(s);
      out.tasks[t] = sh.tasks[t];
    }
  }
  for (size_t t = 0; t < owner.size(); ++t)
    if (owner[t] < 0) throw std::invalid_argument("merge: task " + std::to_string(t) + " is in no shard (missing file?)");
  return out;
}

}  // namespace pullbounds::sweep
