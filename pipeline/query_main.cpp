// pullbounds-query: one bound, printed as one JSON line (a stable interface).
#include "cli.h"
#include "json_output.h"
#include "config/config.h"
#include "io/atomic_output.h"
#include "mechanics/bound_class.h"
#include "model/object_model.h"
#include "online/online_object.h"
#include "mechanics/near_contact.h"
#include "outer/outer_cells.h"
#include "outer/outer_solver.h"
#include "solve/solve_bound.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

namespace {
const char* kUsage =
    "usage: pullbounds-query --config FILE --object NAME --contact K  RHO  --class C [options]\n"
    "       pullbounds-query --polygon \"x1,y1 x2,y2 ...[; x1,y1 ...]\" --contact-point x,y  RHO  --class C\n"
    "                        [--grid-spacing H] [--cop centroid|x,y|press_pull:W] [options]\n"
    "  RHO: --rho R | --rho R1,R2,... | --rho-count N (N values evenly on [-pi, pi]).\n"
    "  C: exact|fraction:F|peshkin. Options: [--solver fast|reference] [--tolerance TOL]\n"
    "  [--support-csv OUT.csv] [--csv OUT.csv | -o OUT.csv] [--outer [--outer-tolerance T]].\n"
    "  Prints one JSON line per rho: {omega_lo, omega_hi (rad per metre of contact travel), status,\n"
    "  proven (false: an end is the bisector bracket's, the covering proof hit its work limit),\n"
    "  cover_lps, cover_moves, n_points, cop, contact (body frame, m), seconds, ...}; with --csv,\n"
    "  writes rho,status,omega_lo,\n"
    "  omega_hi (rad, -, rad/m, rad/m) there instead. --config mode: K is the 0-based contact of\n"
    "  the config's object. --polygon mode (no YAML): the outline's vertices in metres, body frame,\n"
    "  polygons separated by ';', the contact a point on or inside it (--contact-point, or --contact\n"
    "  x,y), H the docs/theory.md §3 grid spacing\n"
    "  (default 0.004 m, in [1e-5, 10]), the CoP the area centroid (default), a point, or\n"
    "  press-pull with weight W in [0, 1). Ranges: |R| <= 100 rad (the bounds are 2 pi periodic),\n"
    "  at most 100000 rho, N in 2..100000, TOL in [1e-14, 1e-2] rad/m.\n"
    "  --outer: also outer_lo, outer_hi (rad/m): bounds for the continuous object (the region itself,\n"
    "  not its grid points; docs/theory.md §10) from outside, within T (default 1e-6, in [1e-12, 1e-2]) rad/m of\n"
    "  the relaxation's roots; outer_status, outer_evaluations, outer_leaves, outer_seconds. With\n"
    "  --csv the columns outer_status,outer_lo,outer_hi follow.\n"
    "  Exit 0: answered (also status infeasible_class); 1: bad input or failure; 2: usage.";

constexpr size_t kMaxQueryRho = 100000;

std::string num(double v) { return pullbounds::cli::json_number(v); }

std::vector<double> rho_values(const pullbounds::cli::Args& args) {
  using pullbounds::cli::UsageError;
  const auto list = args.get("--rho");
  if (list && args.get("--rho-count")) throw UsageError("give --rho or --rho-count, not both");
  if (!list && !args.get("--rho-count")) throw UsageError("--rho R[,R2,...] or --rho-count N is required");
  if (!list) {
    const long n = args.integer("--rho-count", 2, static_cast<long>(kMaxQueryRho));
    return pullbounds::online::uniform_rho(static_cast<size_t>(n));
  }
  std::vector<double> out;
  std::stringstream ss(*list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (out.size() >= kMaxQueryRho) throw UsageError("--rho: at most 100000 values");
    out.push_back(pullbounds::cli::parse_number(item, "--rho", -100.0, 100.0, "rad"));
  }
  if (out.empty()) throw UsageError("--rho: give at least one value");
  return out;
}

// --polygon "x,y x,y ...; x,y ...": polygons separated by ';', vertices by blanks.
std::vector<std::vector<pullbounds::online::Vec2>> polygons_of(const std::string& text) {
  std::vector<std::vector<pullbounds::online::Vec2>> out(1);
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ';');) {
    if (!out.back().empty()) out.emplace_back();
    std::stringstream vs(part);
    for (std::string v; vs >> v;) {
      if (out.back().size() >= 100000) throw pullbounds::cli::UsageError("--polygon: at most 100000 vertices");
      const auto xy = pullbounds::cli::parse_numbers(v, 2, "--polygon vertex x,y", -100.0, 100.0, "m");
      out.back().emplace_back(xy[0], xy[1]);
    }
  }
  if (out.back().empty()) out.pop_back();
  if (out.empty()) throw pullbounds::cli::UsageError("--polygon: give the vertices as \"x1,y1 x2,y2 ...\" (m)");
  return out;
}

pullbounds::online::CopChoice cop_of(const std::string& text) {
  using pullbounds::online::CopChoice;
  if (text == "centroid") return CopChoice::centroid();
  if (text.rfind("press_pull:", 0) == 0)
    return CopChoice::press_pull(pullbounds::cli::parse_number(text.substr(11), "--cop press_pull:W", 0.0, 1.0, ""));
  const auto xy = pullbounds::cli::parse_numbers(text, 2, "--cop x,y", -100.0, 100.0, "m");
  return CopChoice::at({xy[0], xy[1]});
}
// What is asked about: a polygon given on the command line, or a config's
// object and contact; its support set (and the continuous object's cells
// with --outer), the solver and tolerance a config states.
struct Subject {
  std::string name;
  long contact_index = 0;  // -1: a point given by coordinates
  pullbounds::mechanics::SupportSet set;
  double grid_spacing = 0.0;  // h of the set, metres (for the near-contact advice)
  std::optional<pullbounds::mechanics::OuterSet> outer_set;
  pullbounds::solve::SolverMethod method = pullbounds::solve::SolverMethod::Fast;
  double default_tolerance = 1e-10;
  std::vector<std::string> inputs;  // files read (never overwritten by an output)
};

Subject select_subject(const pullbounds::cli::Args& args, const pullbounds::mechanics::BoundClass& bc, bool polygon_mode,
                       bool outer) {
  using namespace pullbounds;
  Subject q;
  std::optional<config::Config> cfg;
  if (polygon_mode) {
    online::ObjectOptions oo;
    oo.grid_spacing = args.number("--grid-spacing", 1e-5, 10.0, "m", 0.004);
    if (auto c = args.get("--cop")) oo.cop = cop_of(*c);
    // A point: --contact-point x,y (the distinct flag), or --contact x,y as before.
    if (args.get("--contact") && args.get("--contact-point"))
      throw cli::UsageError("--contact and --contact-point name the same contact: give one");
    const std::string point = args.get("--contact-point") ? *args.get("--contact-point") : args.require("--contact");
    const auto xy = cli::parse_numbers(point, 2, "--contact-point x,y", -100.0, 100.0, "m");
    const online::Object object(polygons_of(*args.get("--polygon")), oo);
    q.set = object.support_set({xy[0], xy[1]}, bc);
    q.grid_spacing = oo.grid_spacing;
    if (outer)
      q.outer_set = mechanics::make_outer_set(object.outline(), oo.grid_spacing, q.set.contact, q.set.cop, bc, oo.peshkin);
    q.name = "polygon";
    q.contact_index = -1;
  } else {
    q.inputs.push_back(args.require("--config"));
    cfg = config::load_config(q.inputs.back());
    q.method = cfg->solver.method;
    q.default_tolerance = cfg->solver.tolerance;
    if (args.get("--contact-point"))
      throw cli::UsageError("--contact-point goes with --polygon; a config's contacts are chosen by index, --contact K");
    q.name = args.require("--object");
    const config::ObjectSpec* spec = cfg->find_object(q.name);
    if (!spec) {
      std::string names;
      for (size_t i = 0; i < cfg->objects.size() && i < 20; ++i) names += (i ? ", " : "") + cfg->objects[i].name;
      if (cfg->objects.size() > 20) names += ", ... (" + std::to_string(cfg->objects.size()) + " in all)";
      throw cli::UsageError("--object '" + q.name + "': no such object in " + cfg->path + " (has: " + names + ")");
    }
    q.contact_index = args.integer("--contact", 0, static_cast<long>(spec->contacts.size()) - 1);
    const model::ObjectModel m = model::build_model(*spec);
    q.set = m.support_set(static_cast<size_t>(q.contact_index), bc);
    q.grid_spacing = spec->grid_spacing;
    if (outer)
      q.outer_set = mechanics::make_outer_set(spec->outline, spec->grid_spacing, q.set.contact, q.set.cop, bc, spec->peshkin);
  }
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-query", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv,
                   {"--config", "--object", "--contact", "--contact-point", "--rho", "--rho-count", "--class", "--solver", "--tolerance",
                    "--support-csv", "--csv", "-o", "--polygon", "--grid-spacing", "--cop", "--outer-tolerance"},
                   {"--outer"});
    if (!args.positionals().empty()) throw cli::UsageError("unexpected argument " + args.positionals()[0]);
    const bool polygon_mode = args.get("--polygon").has_value();
    if (polygon_mode && (args.get("--config") || args.get("--object")))
      throw cli::UsageError("give --polygon or --config/--object, not both");
    if (!polygon_mode && (args.get("--grid-spacing") || args.get("--cop")))
      throw cli::UsageError("--grid-spacing and --cop go with --polygon (a config states them)");
    mechanics::BoundClass bc;
    try {
      bc = mechanics::parse_bound_class(args.require("--class"));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--class ") + e.what());
    }
    const bool outer = args.has("--outer");
    if (!outer && args.get("--outer-tolerance")) throw cli::UsageError("--outer-tolerance goes with --outer");
    const Subject subject = select_subject(args, bc, polygon_mode, outer);
    const mechanics::SupportSet& set = subject.set;
    solve::SolverMethod method = subject.method;  // --solver overrides the config's
    if (const std::string advice = mechanics::near_contact_advice((set.cop - set.contact).norm(), subject.grid_spacing);
        !advice.empty())
      cli::print_advisories("pullbounds-query", {advice});
    const std::vector<double> rhos = rho_values(args);
    if (auto s = args.get("--solver")) {
      try {
        method = solve::parse_solver_method(*s);
      } catch (const std::invalid_argument& e) {
        throw cli::UsageError(std::string("--solver ") + e.what());
      }
    }
    const double tol = args.number("--tolerance", 1e-14, 1e-2, "rad/m", subject.default_tolerance);
    // -o is --csv, as every stage's output flag.
    if (args.get("--csv") && args.get("-o")) throw cli::UsageError("-o and --csv are the same output: give one");
    const auto csv = args.get("--csv") ? args.get("--csv") : args.get("-o");
    if (csv) io::refuse_output_equal_to_input(*csv, subject.inputs);
    if (auto sc = args.get("--support-csv")) io::refuse_output_equal_to_input(*sc, subject.inputs);
    if (csv && args.get("--support-csv") && *csv == *args.get("--support-csv"))
      throw cli::UsageError("--csv and --support-csv name the same file");

    solve::OuterOptions outer_options;
    if (outer) outer_options.tolerance = args.number("--outer-tolerance", 1e-12, 1e-2, "rad/m", 1e-6);
    std::vector<solve::BoundResult> results(rhos.size());
    std::vector<solve::OuterResult> outers(outer ? rhos.size() : 0);
    std::vector<double> seconds(rhos.size()), outer_seconds(outers.size());
    std::optional<solve::OuterSolver> outer_solver;
    if (outer) outer_solver.emplace(outer_options);
    for (size_t j = 0; j < rhos.size(); ++j) {
      const auto t0 = std::chrono::steady_clock::now();
      results[j] = solve::solve_bound(set, rhos[j], method, tol);
      const auto t1 = std::chrono::steady_clock::now();
      seconds[j] = std::chrono::duration<double>(t1 - t0).count();
      if (!outer) continue;
      // Start the outer searches at the inner bounds (inside the continuous
      // interval for exact and Peshkin); any start gives a valid result.
      const bool ok = results[j].status == solve::BoundStatus::Ok;
      const double rho = std::remainder(rhos[j], 2.0 * kPi);
      outers[j] = outer_solver->solve(*subject.outer_set, rho, rho, ok ? results[j].omega_lo : 0.0,
                                      ok ? results[j].omega_hi : 0.0);
      outer_seconds[j] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
    if (auto csv = args.get("--support-csv")) {
      {
        std::ostringstream f;
        f << "x,y\n";
        char buf[80];
        for (const auto& p : set.points) {
          std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", p.x(), p.y());
          f << buf;
        }
        io::write_text_atomically(*csv, f.str());
      }
    }
    bool failed = false;
    if (csv) {
      {
        std::ostringstream f;
        f << "rho,status,omega_lo,omega_hi" << (outer ? ",outer_status,outer_lo,outer_hi" : "") << "\n";
        for (size_t j = 0; j < rhos.size(); ++j) {
          const bool ok = results[j].status == solve::BoundStatus::Ok;
          f << num(rhos[j]) << "," << solve::to_string(results[j].status) << "," << (ok ? num(results[j].omega_lo) : "")
            << "," << (ok ? num(results[j].omega_hi) : "");
          if (outer) {
            const bool ook = outers[j].usable();
            f << "," << solve::to_string(outers[j].status) << "," << (ook ? num(outers[j].outer_lo) : "") << ","
              << (ook ? num(outers[j].outer_hi) : "");
          }
          f << "\n";
        }
        io::write_text_atomically(*csv, f.str());
      }
    }
    for (size_t j = 0; j < rhos.size(); ++j) {
      const solve::BoundResult& r = results[j];
      failed = failed || r.status == solve::BoundStatus::Failed ||
               (outer && outers[j].status == solve::BoundStatus::Failed);
      if (csv) continue;
      cli::BoundQuery q;
      q.object = subject.name;
      q.contact_index = subject.contact_index;
      q.bound_class = bc;
      q.rho = rhos[j];
      q.method = method;
      q.tolerance = tol;
      q.seconds = seconds[j];
      std::optional<cli::OuterQuery> o;
      if (outer) o = cli::OuterQuery{outers[j], subject.outer_set->size(), subject.outer_set->side, outer_options.tolerance, outer_seconds[j]};
      std::cout << cli::to_json(q, set, r, o) << "\n";
    }
    std::cout.flush();
    return failed ? 1 : 0;
  });
}
