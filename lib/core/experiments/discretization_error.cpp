#include "experiments/discretization_error.h"
#include "pullbounds/angles.h"

#include "experiments/convergence_distance.h"

#include "experiments/table1.h"
#include "mechanics/bound_class.h"
#include "outer/outer_cells.h"
#include "model/object_model.h"
#include "parallel/parallel_for.h"
#include "outer/outer_solver.h"
#include "solve/solve_bound.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>
#include <tuple>
#include <stdexcept>

namespace pullbounds::experiments {

namespace {
struct Task {
  size_t object, contact, bound_class;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double t = pos - static_cast<double>(i);
  return i + 1 < v.size() ? (1 - t) * v[i] + t * v[i + 1] : v[i];
}

std::string num(double v) { return mechanics::format_number(v); }  // shortest round-trip
}  // namespace

std::vector<DiscretizationRow> discretization_error(const config::Config& config, const DiscretizationOptions& options,
                                                    void (*progress)(size_t, size_t, void*), void* progress_data) {
  if (options.every < 1 || options.every > 100000) throw std::invalid_argument("every must be in 1..100000");
  if (!(options.outer_tolerance >= 1e-12 && options.outer_tolerance <= 1e-2))
    throw std::invalid_argument("outer tolerance must be in [1e-12, 1e-2] rad/m");
  std::string label = options.label;
  if (label.empty()) {
    label = config.name;
    std::transform(label.begin(), label.end(), label.begin(), [](unsigned char c) { return std::toupper(c); });
  }
  const std::vector<model::ObjectModel> models = model::build_models(config);
  std::vector<Task> tasks;
  for (size_t o = 0; o < models.size(); ++o)
    for (size_t k = 0; k < models[o].spec.contacts.size(); ++k)
      for (size_t c = 0; c < config.classes.size(); ++c) tasks.push_back({o, k, c});
  std::vector<size_t> rho_index;
  for (size_t j = 0; j < config.rho.size(); j += static_cast<size_t>(options.every)) rho_index.push_back(j);
  std::vector<std::vector<DiscretizationRow>> out(tasks.size());
  std::mutex mutex;
  size_t done = 0;
  solve::OuterOptions oo;
  oo.tolerance = options.outer_tolerance;
  parallel::for_each_index(static_cast<long>(tasks.size()), options.threads, [&](long t) {
    const Task& task = tasks[static_cast<size_t>(t)];
    const model::ObjectModel& m = models[task.object];
    const mechanics::BoundClass& bc = config.classes[task.bound_class];
    const mechanics::SupportSet set = m.support_set(task.contact, bc);
    const mechanics::OuterSet outer = mechanics::make_outer_set(m.spec.outline, m.spec.grid_spacing, set.contact,
                                                                set.cop, bc, m.spec.peshkin);
    solve::OuterSolver solver(oo);
    for (size_t j : rho_index) {
      DiscretizationRow row;
      row.object = m.spec.name;
      row.family = family_of(m.spec.name, label);
      row.bound_class = bc.key();
      row.contact = static_cast<int>(task.contact);
      row.rho = config.rho[j];
      const solve::BoundResult b = solve::solve_bound(set, row.rho, solve::SolverMethod::Fast, config.solver.tolerance);
      row.status = solve::to_string(b.status);
      row.omega_lo = b.omega_lo;
      row.omega_hi = b.omega_hi;
      const auto t0 = std::chrono::steady_clock::now();
      const double rho = std::remainder(row.rho, 2.0 * kPi);
      const solve::OuterResult r =
          solver.solve(outer, rho, rho, b.usable() ? b.omega_lo : 0.0, b.usable() ? b.omega_hi : 0.0);
      row.outer_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      row.outer_status = solve::to_string(r.status);
      row.outer_lo = r.outer_lo;
      row.outer_hi = r.outer_hi;
      row.outer_evaluations = r.evaluations;
      out[static_cast<size_t>(t)].push_back(row);
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (progress) progress(done, tasks.size(), progress_data);
  });
  std::vector<DiscretizationRow> rows;
  for (auto& v : out) rows.insert(rows.end(), v.begin(), v.end());
  return rows;
}

std::vector<DiscretizationSummary> summarize(const std::vector<DiscretizationRow>& rows) {
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<const DiscretizationRow*>> groups;
  for (const auto& r : rows) {
    const auto key = std::make_pair(r.family, r.bound_class);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<DiscretizationSummary> out;
  for (const auto& key : order) {
    DiscretizationSummary s;
    s.family = key.first;
    s.bound_class = key.second;
    std::vector<double> e, rel;
    for (const DiscretizationRow* r : groups[key]) {
      if (!r->usable()) continue;
      const double inner = r->omega_hi - r->omega_lo;
      const double d = (r->outer_hi - r->outer_lo) - inner;
      e.push_back(d);
      if (inner > 0) rel.push_back(d / inner);
      s.negative += d < 0 ? 1 : 0;
    }
    s.n = static_cast<int>(e.size());
    s.median = quantile(e, 0.5);
    s.p95 = quantile(e, 0.95);
    s.median_relative = quantile(rel, 0.5);
    s.p95_relative = quantile(rel, 0.95);
    out.push_back(s);
  }
  return out;
}

std::vector<DiscretizationTable1> table1_from_rows(const std::vector<DiscretizationRow>& rows) {
  // Configurations in first-seen order, rows of each sorted by rho.
  using Key = std::tuple<std::string, std::string, int, std::string>;  // family, object, contact, class
  std::vector<Key> order;
  std::map<Key, std::vector<const DiscretizationRow*>> configs;
  for (const auto& r : rows) {
    const Key k{r.family, r.object, r.contact, r.bound_class};
    if (!configs.count(k)) {
      order.push_back(k);
      configs[k];  // seen, possibly without a row in range
    }
    if (r.rho >= 0.0 && r.rho <= 0.5 * kPi + 1e-12) configs[k].push_back(&r);
  }
  std::vector<DiscretizationTable1> out;
  std::map<std::pair<std::string, std::string>, size_t> index;
  std::map<std::pair<std::string, std::string>, std::vector<double>> inner[2], outer[2];
  for (const Key& k : order) {
    const auto fk = std::make_pair(std::get<0>(k), std::get<3>(k));
    if (!index.count(fk)) {
      index[fk] = out.size();
      out.push_back({});
      out.back().family = fk.first;
      out.back().bound_class = fk.second;
    }
    auto& v = configs[k];
    std::sort(v.begin(), v.end(), [](const DiscretizationRow* a, const DiscretizationRow* b) { return a->rho < b->rho; });
    if (v.size() < 2 || v.front()->rho > 0.0 || v.back()->rho < 0.5 * kPi - 1e-9) continue;
    if (!std::all_of(v.begin(), v.end(), [](const DiscretizationRow* r) { return r->usable(); })) continue;
    ++out[index[fk]].configurations;
    std::vector<double> rho, curves[4];  // inner hi, inner lo, outer hi, outer lo
    for (const DiscretizationRow* r : v) {
      rho.push_back(r->rho);
      curves[0].push_back(r->omega_hi);
      curves[1].push_back(r->omega_lo);
      curves[2].push_back(r->outer_hi);
      curves[3].push_back(r->outer_lo);
    }
    for (int c = 0; c < 4; ++c) {
      const ConvergenceDistance d = distance_to_converge(linear_interpolant(rho, curves[c]));
      if (!d.usable()) continue;
      // curves 0, 1 are the inner upper, lower; 2, 3 the outer upper, lower.
      // (A conditional between the two arrays, indexed, is miscompiled by
      // GCC 12 with -fsanitize=undefined: both outer curves land in outer[1].)
      std::vector<double>& distances = c < 2 ? inner[c][fk] : outer[c - 2][fk];
      distances.push_back(d.distance);
    }
  }
  for (auto& t : out) {
    const auto fk = std::make_pair(t.family, t.bound_class);
    for (int s = 0; s < 2; ++s) {
      auto stats = [](const std::vector<double>& x, double& mean, double& sd) {
        mean = sd = 0.0;
        if (x.empty()) return;
        for (double v : x) mean += v;
        mean /= static_cast<double>(x.size());
        for (double v : x) sd += (v - mean) * (v - mean);
        sd = x.size() > 1 ? std::sqrt(sd / static_cast<double>(x.size() - 1)) : 0.0;
      };
      stats(inner[s][fk], t.inner_mean[s], t.inner_sd[s]);
      stats(outer[s][fk], t.outer_mean[s], t.outer_sd[s]);
      t.inner_converged[s] = static_cast<int>(inner[s][fk].size());
      t.outer_converged[s] = static_cast<int>(outer[s][fk].size());
    }
  }
  return out;
}

std::string table1_markdown(const std::vector<DiscretizationTable1>& t) {
  std::ostringstream f;
  char buf[320];
  f << "\n### Table I from the inner and the outer bounds (at these rows)\n\n"
    << "Distance to converge from rho = 90 to 1 degree (m, mean +- sample sd over the configurations that\n"
    << "converge), the rows at 0 <= rho <= pi/2 joined linearly: the same coarse grid for both columns, so\n"
    << "they differ only by the bounds (pullbounds-report has the sample-grid Table I).\n\n"
    << "| family | class | configurations | inner upper | outer upper | inner lower | outer lower |\n"
    << "|---|---|---:|---:|---:|---:|---:|\n";
  for (const auto& r : t) {
    auto cell = [](double mean, double sd, int n) {
      char b[64];
      if (n == 0) return std::string("n/a");
      std::snprintf(b, sizeof b, "%.4f +- %.4f (%d)", mean, sd, n);
      return std::string(b);
    };
    std::snprintf(buf, sizeof buf, "| %s | %s | %d | %s | %s | %s | %s |\n", r.family.c_str(), r.bound_class.c_str(),
                  r.configurations, cell(r.inner_mean[0], r.inner_sd[0], r.inner_converged[0]).c_str(),
                  cell(r.outer_mean[0], r.outer_sd[0], r.outer_converged[0]).c_str(),
                  cell(r.inner_mean[1], r.inner_sd[1], r.inner_converged[1]).c_str(),
                  cell(r.outer_mean[1], r.outer_sd[1], r.outer_converged[1]).c_str());
    f << buf;
  }
  return f.str();
}

std::string discretization_csv(const std::vector<DiscretizationRow>& rows) {
  std::ostringstream f;
  f << "object,family,contact,class,rho,status,omega_lo,omega_hi,outer_status,outer_lo,outer_hi,outer_evaluations,"
       "outer_seconds\n";
  for (const auto& r : rows) {
    const bool ok = r.status == "ok", ook = r.outer_status == "ok";
    f << r.object << "," << r.family << "," << r.contact << "," << r.bound_class << "," << num(r.rho) << ","
      << r.status << "," << (ok ? num(r.omega_lo) : "") << "," << (ok ? num(r.omega_hi) : "") << "," << r.outer_status
      << "," << (ook ? num(r.outer_lo) : "") << "," << (ook ? num(r.outer_hi) : "") << "," << r.outer_evaluations
      << "," << num(r.outer_seconds) << "\n";
  }
  return f.str();
}

std::string discretization_markdown(const std::vector<DiscretizationSummary>& summaries, const std::string& title) {
  std::ostringstream f;
  char buf[256];
  f << "### " << title << "\n\n"
    << "e = outer width - inner width (rad/m; outer: the continuous object, docs/theory.md §10), relative to the inner width.\n"
    << "n: configurations x rho with both bounds; e < 0: the discrete interval is wider than the continuum's\n"
    << "outer one (possible only for the fraction class, whose discrete model is not a subset).\n\n"
    << "| family | class | n | median e | p95 e | median e/width | p95 e/width | e < 0 |\n"
    << "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& s : summaries) {
    auto pct = [](double v) {
      char b[32];
      if (std::isnan(v)) return std::string("n/a");
      std::snprintf(b, sizeof b, "%.2f%%", 100 * v);
      return std::string(b);
    };
    std::snprintf(buf, sizeof buf, "| %s | %s | %d | %.4f | %.4f | %s | %s | %d |\n", s.family.c_str(),
                  s.bound_class.c_str(), s.n, s.median, s.p95, pct(s.median_relative).c_str(),
                  pct(s.p95_relative).c_str(), s.negative);
    f << buf;
  }
  return f.str();
}

}  // namespace pullbounds::experiments
