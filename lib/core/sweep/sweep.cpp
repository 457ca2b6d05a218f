#include "sweep/sweep.h"

#include "solve/fast_solver.h"
#include "solve/reference_solver.h"

#include <omp.h>

#include <atomic>
#include <stdexcept>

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
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw std::invalid_argument("--shard '" + text + "': need 0 <= k < n");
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

std::vector<TaskIndex> enumerate_tasks(const config::Config& config) {
  std::vector<TaskIndex> tasks;
  for (size_t o = 0; o < config.objects.size(); ++o)
    for (size_t k = 0; k < config.objects[o].contacts.size(); ++k)
      for (size_t c = 0; c < config.classes.size(); ++c) tasks.push_back({o, k, c});
  return tasks;
}

SweepResult run_sweep(const config::Config& config, const std::vector<model::ObjectModel>& models,
                      const Shard& shard, int threads, const Progress& progress) {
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
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < n_mine; ++i) {
    const size_t t = mine[static_cast<size_t>(i)];
    const TaskIndex& ti = tasks[t];
    const auto set = models[ti.object].support_set(ti.contact, config.classes[ti.bound_class]);
    TaskResult& r = result.tasks[t];
    r.done = true;
    r.n_points = static_cast<int>(set.points.size());
    r.mass_cap = set.mass_cap;
    const size_t n = result.rho_dense.size();
    r.omega_lo.assign(n, 0.0);
    r.omega_hi.assign(n, 0.0);
    r.status.assign(n, 0);
    solve::FastSolver fast(solve::FastOptions{config.solver.tolerance});
    for (size_t j = 0; j < n; ++j) {
      const double rho = result.rho_dense[j];
      const solve::BoundResult b =
          config.solver.method == solve::SolverMethod::Fast
              ? fast.solve(set, rho)
              : solve::solve_reference(set, rho, solve::ReferenceOptions{std::max(config.solver.tolerance, 1e-7)});
      r.status[j] = static_cast<int32_t>(b.status);
      r.evaluations += b.evaluations;
      if (b.status == solve::BoundStatus::Ok) {
        r.omega_lo[j] = b.omega_lo;
        r.omega_hi[j] = b.omega_hi;
      }
    }
    const size_t d = ++done;
    if (progress) {
#pragma omp critical(pullbounds_progress)
      progress(d, mine.size());
    }
  }
  return result;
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
