// pullbounds-query: one bound, printed as one JSON line (a stable interface).
#include "cli.h"
#include "config/config.h"
#include "io/atomic_output.h"
#include "mechanics/bound_class.h"
#include "model/object_model.h"
#include "solve/solve_bound.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {
const char* kUsage =
    "usage: pullbounds-query --config FILE --object NAME --contact K --rho R\n"
    "                        --class exact|fraction:F|peshkin [--solver fast|reference]\n"
    "                        [--tolerance TOL] [--support-csv OUT.csv]\n"
    "  Prints {omega_lo, omega_hi (rad per metre of contact travel), n_points, cop, contact\n"
    "  (body frame, m), seconds, ...} as one JSON line. K is 0-based; R in radians, |R| <= 100\n"
    "  (the bounds are 2 pi periodic in R); TOL in [1e-14, 1e-2] rad/m.\n"
    "  Exit 0: answered (also status infeasible_class); 1: bad input or failure; 2: usage.";

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-query", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv,
                   {"--config", "--object", "--contact", "--rho", "--class", "--solver", "--tolerance",
                    "--support-csv"},
                   {});
    if (!args.positionals().empty()) throw cli::UsageError("unexpected argument " + args.positionals()[0]);
    const config::Config cfg = config::load_config(args.require("--config"));
    const std::string name = args.require("--object");
    const config::ObjectSpec* spec = cfg.find_object(name);
    if (!spec) throw cli::UsageError("--object '" + name + "': no such object in " + cfg.path);
    const long k = args.integer("--contact", 0, static_cast<long>(spec->contacts.size()) - 1);
    const double rho = args.number("--rho", -100.0, 100.0, "rad");
    mechanics::BoundClass bc;
    try {
      bc = mechanics::parse_bound_class(args.require("--class"));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--class ") + e.what());
    }
    solve::SolverMethod method = cfg.solver.method;
    if (auto s = args.get("--solver")) {
      try {
        method = solve::parse_solver_method(*s);
      } catch (const std::invalid_argument& e) {
        throw cli::UsageError(std::string("--solver ") + e.what());
      }
    }
    const double tol = args.number("--tolerance", 1e-14, 1e-2, "rad/m", cfg.solver.tolerance);

    const model::ObjectModel m = model::build_model(*spec);
    const mechanics::SupportSet set = m.support_set(static_cast<size_t>(k), bc);
    const auto t0 = std::chrono::steady_clock::now();
    const solve::BoundResult r = solve::solve_bound(set, rho, method, tol);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (auto csv = args.get("--support-csv")) {
      io::refuse_output_equal_to_input(*csv, {args.require("--config")});
      io::AtomicOutput out(*csv, io::AtomicOutput::Kind::Stream);
      {
        std::ofstream f(out.temporary_path());
        f << "x,y\n";
        char buf[80];
        for (const auto& p : set.points) {
          std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", p.x(), p.y());
          f << buf;
        }
        if (!f) throw std::runtime_error("cannot write " + *csv);
      }
      out.commit();
    }
    const bool ok = r.status == solve::BoundStatus::Ok;
    std::ostringstream js;
    js << "{\"object\":\"" << name << "\",\"contact_index\":" << k << ",\"class\":\"" << bc.to_string()
       << "\",\"rho\":" << num(rho) << ",\"solver\":\"" << solve::to_string(method) << "\",\"status\":\""
       << solve::to_string(r.status) << "\",\"omega_lo\":" << (ok ? num(r.omega_lo) : "null")
       << ",\"omega_hi\":" << (ok ? num(r.omega_hi) : "null") << ",\"units\":\"rad/m\""
       << ",\"n_points\":" << set.points.size() << ",\"cop\":[" << num(set.cop.x()) << "," << num(set.cop.y())
       << "],\"contact\":[" << num(set.contact.x()) << "," << num(set.contact.y())
       << "],\"tolerance\":" << num(tol) << ",\"evaluations\":" << r.evaluations << ",\"seconds\":" << num(seconds);
    if (!r.message.empty()) js << ",\"message\":\"" << r.message << "\"";
    js << "}";
    std::cout << js.str() << std::endl;
    return r.status == solve::BoundStatus::Failed ? 1 : 0;
  });
}
