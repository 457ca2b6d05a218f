#include "table/table_recompute.h"

#include "mechanics/bound_class.h"
#include "mechanics/support_set.h"
#include "parallel/parallel_for.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/h5io.h"
#include "solve/fast_solver.h"
#include "solve/frame_problem.h"
#include "solve/omega_cover.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>

namespace pullbounds::table {
namespace {

constexpr size_t kMaxProblems = 5;
constexpr long kChunk = 64;  // items per solver (fixed: results do not depend on the thread count)

struct Group {
  const ObjectEntry* object;
  size_t contact;
  const BoundCurves* curves;
  mechanics::SupportSet set;
};

struct Item {
  size_t group;
  long index;  // sample index, or cell index
};

double slack(double tolerance, double omega) { return 4.0 * tolerance + 1e-9 * std::abs(omega); }

solve::CoverOptions cover_options(double tolerance) {
  solve::CoverOptions o;
  o.tolerance = tolerance;
  return o;
}

std::vector<Item> choose(std::vector<Item> all, long count, std::mt19937_64& rng) {
  if (count < 0 || static_cast<size_t>(count) >= all.size()) return all;
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(static_cast<size_t>(count));
  std::sort(all.begin(), all.end(), [](const Item& a, const Item& b) {
    return a.group != b.group ? a.group < b.group : a.index < b.index;
  });
  return all;
}

struct Partial {
  long solves = 0, mismatches = 0;
  double worst_sample = 0.0, worst_cell = 0.0;
  std::vector<std::string> problems;
  void problem(const std::string& p) {
    ++mismatches;
    if (problems.size() < kMaxProblems) problems.push_back(p);
  }
};

// The end a covering proves from `from` (rad/m) outwards at rho: `from` itself
// (up to its steps next to a root) when nothing beyond is feasible, further
// out when something is.
double proven_beyond(solve::OmegaCover& cover, const mechanics::SupportSet& set, double rho, solve::RootEnd which,
                     double from) {
  const solve::FrameProblem fp = solve::make_frame_problem(set, rho);
  return cover.cover(fp, which, from).end;
}

std::string where(const Group& g) {
  return g.object->name + "/" + schema::contact_group(g.contact) + "/" + g.curves->class_key;
}

// Checks `items` in fixed chunks of kChunk, in parallel (the results do not
// depend on the thread count). Within a chunk one FastSolver per group,
// walking rho in the items' order as the sweep does per task (a warm start
// from another support set may land on a looser, still valid, end: not what
// the table's sweep computed), one covering and one random stream seeded by
// the chunk. body(item, group, solver, cover, rng, out) for every item.
template <class Body>
std::vector<Partial> check_in_chunks(const std::vector<Item>& items, const std::vector<Group>& groups, double tol,
                                     int threads, uint64_t seed, Body body) {
  const long chunks = (static_cast<long>(items.size()) + kChunk - 1) / kChunk;
  std::vector<Partial> parts(static_cast<size_t>(chunks));
  parallel::for_each_index(chunks, threads, [&](long chunk) {
    std::optional<solve::FastSolver> solver;
    size_t solver_group = static_cast<size_t>(-1);
    solve::OmegaCover cover(cover_options(tol));
    std::mt19937_64 rng(seed ^ (0x9e3779b97f4a7c15ULL * static_cast<uint64_t>(chunk + 1)));
    Partial& out = parts[static_cast<size_t>(chunk)];
    for (long i = chunk * kChunk; i < std::min<long>((chunk + 1) * kChunk, static_cast<long>(items.size())); ++i) {
      const Item& it = items[static_cast<size_t>(i)];
      if (it.group != solver_group) {
        solver.emplace(solve::FastOptions{tol});
        solver_group = it.group;
      }
      body(it, groups[it.group], *solver, cover, rng, out);
    }
  });
  return parts;
}

}  // namespace

double table_solver_tolerance(const Table& table) {
  try {
    const YAML::Node root = YAML::Load(table.config_text());
    if (root["solver"] && root["solver"]["tolerance"]) {
      const double t = root["solver"]["tolerance"].as<double>();
      if (t >= 1e-14 && t <= 1.0) return t;
    }
  } catch (const YAML::Exception&) {
  }
  return 1e-10;
}

RecomputeReport recompute_table(const Table& table, const std::string& path, const RecomputeOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RecomputeReport report;
  // The support sets, from the geometry the table embeds.
  const h5::File file = h5::File::open_read(path);
  h5::Handle objects = h5::open_group(file.root(), schema::kObjects);
  const h5::Node on{objects.id(), path, std::string("/") + schema::kObjects};
  std::vector<Group> groups;
  for (const ObjectEntry& o : table.objects()) {
    h5::Handle og = h5::open_group(on, o.name);
    const h5::Node obn{og.id(), path, on.path + "/" + o.name};
    mechanics::PeshkinDisc disc;
    disc.vertices = static_cast<int>(h5::read_attr_int(obn, schema::kAttrPeshkinDiscVertices));
    disc.grid_spacing = h5::read_attr_double(obn, schema::kAttrPeshkinGridSpacing);
    geometry::Region region;
    for (const auto& poly : o.outline) {
      geometry::Polygon p;
      for (const Point2& v : poly) p.vertices.emplace_back(v.x, v.y);
      region.push_back(p);
    }
    std::vector<geometry::Vec2> support;
    for (const Point2& s : o.support) support.emplace_back(s.x, s.y);
    for (size_t k = 0; k < o.contacts.size(); ++k) {
      const ContactEntry& c = o.contacts[k];
      for (const BoundCurves& curves : c.classes) {
        Group g{&o, k, &curves, {}};
        g.set = mechanics::make_support_set(support, region, {c.contact.x, c.contact.y}, {c.cop.x, c.cop.y},
                                            mechanics::parse_bound_class(curves.class_key), disc);
        groups.push_back(std::move(g));
      }
    }
  }
  std::mt19937_64 rng(options.seed);
  std::vector<Item> samples, cells;
  for (size_t g = 0; g < groups.size(); ++g) {
    const BoundCurves& k = *groups[g].curves;
    if (!k.feasible) {
      samples.push_back({g, -1});  // an empty class: one solve must agree
      continue;
    }
    for (size_t j = 0; j < k.omega_lo.size(); ++j) samples.push_back({g, static_cast<long>(j)});
    for (size_t c = 0; c < k.cells.size(); ++c)
      if (k.cells.certified(c)) cells.push_back({g, static_cast<long>(c)});
  }
  samples = choose(std::move(samples), options.samples, rng);
  cells = choose(std::move(cells), options.cells, rng);
  const double tol = options.tolerance;

  // Samples.
  const std::vector<Partial> sp = check_in_chunks(
      samples, groups, tol, options.threads, options.seed,
      [&](const Item& it, const Group& g, solve::FastSolver& fast, solve::OmegaCover& fp_cover, std::mt19937_64&,
          Partial& out) {
        const BoundCurves& k = *g.curves;
        const ContactEntry& c = g.object->contacts[g.contact];
        ++out.solves;
        if (it.index < 0) {
          const solve::BoundResult b = fast.solve(g.set, 0.3);
          if (b.status != solve::BoundStatus::InfeasibleClass)
            out.problem(where(g) + ": marked empty (feasible = 0), but the class has distributions");
          return;
        }
        const size_t j = static_cast<size_t>(it.index);
        const double rho = c.rho[j];
        const solve::BoundResult b = fast.solve(g.set, rho);
        const bool stored_ok = k.status[j] == BoundStatus::Ok;
        if ((b.status == solve::BoundStatus::Ok) != stored_ok) {
          out.problem(where(g) + "/status[" + std::to_string(j) + "]: stored " + to_string(k.status[j]) +
                      ", recomputed " + solve::to_string(b.status));
          return;
        }
        if (!stored_ok) return;
        const double sl = slack(tol, std::max(std::abs(b.omega_lo), std::abs(b.omega_hi)));
        // Stored further out than recomputed: an outward edit (or a looser
        // sweep), refused. Stored further in: either an inward edit or a
        // recomputation that landed on a looser valid end; a covering from the
        // stored value decides (it moves only past a feasible omega).
        double lo_in = b.omega_lo - k.omega_lo[j];   // > 0: the stored lower end is further out
        double hi_in = k.omega_hi[j] - b.omega_hi;   // > 0: the stored upper end is further out
        if (lo_in < -sl)
          lo_in = k.omega_lo[j] - proven_beyond(fp_cover, g.set, rho, solve::RootEnd::Lower, k.omega_lo[j]);
        if (hi_in < -sl)
          hi_in = proven_beyond(fp_cover, g.set, rho, solve::RootEnd::Upper, k.omega_hi[j]) - k.omega_hi[j];
        const double d = std::max(std::abs(lo_in), std::abs(hi_in));
        out.worst_sample = std::max(out.worst_sample, d);
        if (d > sl) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "[%zu] (rho = %.6f): stored [%.12g, %.12g], recomputed [%.12g, %.12g] rad/m",
                        j, rho, k.omega_lo[j], k.omega_hi[j], b.omega_lo, b.omega_hi);
          out.problem(where(g) + "/samples" + buf);
        }
      });

  // Cells: the point solves at the ends and inside lie within each cell.
  const std::vector<Partial> cp = check_in_chunks(
      cells, groups, tol, options.threads, options.seed,
      [&](const Item& it, const Group& g, solve::FastSolver& fast, solve::OmegaCover& fp_cover,
          std::mt19937_64& local, Partial& out) {
          std::uniform_real_distribution<double> u(0.0, 1.0);
        const BoundCurves& k = *g.curves;
        const size_t c = static_cast<size_t>(it.index);
        const double a = k.cells.rho[c], b = k.cells.rho[c + 1];
        std::vector<double> probes{a, b};
        for (int p = 0; p < options.probes_per_cell; ++p) probes.push_back(a + u(local) * (b - a));
        for (double rho : probes) {
          const solve::BoundResult r = fast.solve(g.set, rho);
          ++out.solves;
          if (r.status != solve::BoundStatus::Ok) {
            out.problem(where(g) + "/cells[" + std::to_string(c) + "]: certified, but the point solve at rho " +
                        std::to_string(rho) + " says " + solve::to_string(r.status));
            continue;
          }
          const double s = std::sin(rho);
          const double up = k.cells.line_at(BoundSide::Upper, c, s);
          const double lo = k.cells.line_at(BoundSide::Lower, c, s);
          double excess = std::max(r.omega_hi - up, lo - r.omega_lo);
          if (excess > slack(tol, std::max(std::abs(up), std::abs(lo)))) {
            // The point solve may be looser than the truth (a valid end further
            // out): the cell is checked by proof instead, a covering from the
            // cell's own bound (omega_cover.h), which moves only where a
            // feasible omega lies beyond it.
            excess = std::max(proven_beyond(fp_cover, g.set, rho, solve::RootEnd::Upper, up) - up,
                              lo - proven_beyond(fp_cover, g.set, rho, solve::RootEnd::Lower, lo));
          }
          out.worst_cell = std::max(out.worst_cell, excess);
          if (excess > slack(tol, std::max(std::abs(up), std::abs(lo)))) {
            char buf[220];
            std::snprintf(buf, sizeof buf,
                          "[%zu] [%.6f, %.6f]: at rho %.6f the recomputed [%.12g, %.12g] leaves the cell [%.12g, "
                          "%.12g] rad/m",
                          c, a, b, rho, r.omega_lo, r.omega_hi, lo, up);
            out.problem(where(g) + "/cells" + buf);
          }
        }
      });

  for (const auto* parts : {&sp, &cp})
    for (const Partial& p : *parts) {
      report.point_solves += p.solves;
      report.mismatches += p.mismatches;
      report.worst_sample_delta = std::max(report.worst_sample_delta, p.worst_sample);
      report.worst_cell_excess = std::max(report.worst_cell_excess, p.worst_cell);
      for (const auto& pr : p.problems)
        if (report.problems.size() < kMaxProblems) report.problems.push_back(pr);
    }
  for (const Item& it : samples) (it.index < 0 ? report.empty_classes : report.samples) += 1;
  report.cells = static_cast<long>(cells.size());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace pullbounds::table
