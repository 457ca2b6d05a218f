// pullbounds-simulate: the true motion under one pressure distribution
// beside the guaranteed bounds of a table, along a path (a stable interface: flags and CSV columns as --help states).
#include "cli.h"
#include "plan_csv.h"
#include "io/atomic_output.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"
#include "simulate/table_contact.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <iostream>
#include <sstream>

namespace {
const char* kUsage =
    "usage: pullbounds-simulate --table T.h5 --object O --contact K --class C --path PATH.csv\n"
    "                           --start x,y,theta [--distribution uniform|random:SEED|extreme:SEED]\n"
    "                           [--start-bounds LOWER,UPPER] [--tolerance TOL] [--rates certified|fits]\n"
    "                           [-o OUT.csv]\n"
    "       pullbounds-simulate --table T.h5 --plan PLAN.csv [--distribution ...] [options]\n"
    "  PATH.csv: one segment per line 'd,phi' (length m, world heading rad). --start: contact\n"
    "  position (m) and theta, the world angle of contact -> CoP (rad, docs/theory.md §2); the bounds start\n"
    "  at [theta, theta] unless --start-bounds. --plan: replays a plan pullbounds-plan wrote (-o):\n"
    "  object, contact, class, path and start from the file (--object/--contact/--class, if given,\n"
    "  must agree; --path, --start and --start-bounds are not taken), and the summary says how far\n"
    "  the bounds are from the plan's guaranteed ones. Writes CSV 's,x,y,theta_true,lower,upper'\n"
    "  (m, m, m, rad, rad, rad; one row per segment end, the start first) to OUT.csv or stdout, and\n"
    "  one summary line to stderr. Limits: segments <= 100 m, path <= 10000 m, |phi| <= 1000 rad,\n"
    "  start x, y in [-1e4, 1e4] m, angles in [-1000, 1000] rad, TOL in [1e-14, 1e-2] rad.\n"
    "  --rates: what the bounds integrate (pullbounds/propagation.h): certified (default: exact\n"
    "  flow of the piecewise-linear certified bound) or fits (Dormand-Prince at TOL).\n"
    "  Exit 0: simulated; 1: bad input or failure; 2: usage.";
}  // namespace

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-simulate", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv,
                   {"--table", "--object", "--contact", "--class", "--path", "--start", "--distribution",
                    "--start-bounds", "--tolerance", "--rates", "--plan", "-o", "--output"},
                   {});
    if (!args.positionals().empty()) throw cli::UsageError("unexpected argument " + args.positionals()[0]);
    const Table table = Table::open(args.require("--table"));
    std::optional<cli::PlanCsv> plan;
    if (auto p = args.get("--plan")) {
      for (const char* flag : {"--path", "--start", "--start-bounds"})
        if (args.get(flag)) throw cli::UsageError(std::string(flag) + ": not with --plan (the plan gives it)");
      plan = cli::read_plan_csv(*p);
    }
    const std::string object_name = plan ? plan->object : args.require("--object");
    if (plan && args.get("--object") && *args.get("--object") != plan->object)
      throw cli::UsageError("--object '" + *args.get("--object") + "' differs from the plan's '" + plan->object + "'");
    const ObjectEntry& object = table.object(object_name);
    const long kmax = static_cast<long>(object.contacts.size()) - 1;
    long k = 0;
    if (plan) {
      k = plan->contact;
      if (k > kmax)
        throw std::runtime_error(*args.get("--plan") + ": contact " + std::to_string(k) + " is not a contact of '" +
                                 object.name + "' in " + table.path());
      if (args.get("--contact") && args.integer("--contact", 0, kmax) != k)
        throw cli::UsageError("--contact differs from the plan's contact " + std::to_string(k));
    } else {
      k = args.integer("--contact", 0, kmax);
    }
    const std::string class_key = plan ? plan->class_key : args.require("--class");
    const BoundCurves& curves = table.curves(object.name, static_cast<size_t>(k), class_key);
    if (plan && args.get("--class") && table.curves(object.name, static_cast<size_t>(k), *args.get("--class")).class_key != curves.class_key)
      throw cli::UsageError("--class differs from the plan's class " + plan->class_key);
    if (!curves.feasible)
      throw EmptyClassError(table.path() + ": class '" + curves.class_key + "' is empty at contact " +
                               std::to_string(k) + " of '" + object.name + "' (docs/theory.md §3): nothing to simulate");
    const std::vector<Segment> path = plan ? plan->path : read_path_csv(args.require("--path"));
    std::vector<double> start;
    std::vector<double> sb;
    if (plan) {
      start = {plan->x0, plan->y0, 0.5 * (plan->lower0 + plan->upper0)};
      sb = {plan->lower0, plan->upper0};
    } else {
      start = cli::parse_numbers(args.require("--start"), 3, "--start x,y,theta", -1e4, 1e4, "m, m, rad");
      sb = {start[2], start[2]};
      if (auto b = args.get("--start-bounds"))
        sb = cli::parse_numbers(*b, 2, "--start-bounds LOWER,UPPER", -1000.0, 1000.0, "rad");
    }
    if (!(std::abs(start[2]) <= 1000.0)) throw cli::UsageError("--start theta must be in [-1000, 1000] rad");
    if (!(sb[0] <= start[2] && start[2] <= sb[1]))
      throw cli::UsageError("--start-bounds must contain the start theta (lower <= theta <= upper)");
    simulate::DistributionSpec spec;
    try {
      spec = simulate::DistributionSpec::parse(args.get("--distribution").value_or("uniform"));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--distribution ") + e.what());
    }
    const double tol = args.number("--tolerance", 1e-14, 1e-2, "rad", 1e-10);

    const simulate::TrueMotion motion =
        simulate::TableContact(object, static_cast<size_t>(k), curves.class_key).motion(spec);
    const auto truth = motion.simulate({start[0], start[1]}, start[2], path, tol);
    PropagationOptions po;
    po.tolerance = tol;
    const std::string rates = args.get("--rates").value_or("certified");
    if (rates != "certified" && rates != "fits") throw cli::UsageError("--rates '" + rates + "': must be certified or fits");
    po.rates = rates == "fits" ? Rates::Fits : Rates::Certified;
    const auto bounds = propagate_bounds(curves, {start[0], start[1]}, {sb[0], sb[1]}, path, po);

    std::ostringstream csv;
    csv << "s,x,y,theta_true,lower,upper\n";
    int outside = 0;
    double worst = 0.0;
    char line[256];
    for (size_t i = 0; i < truth.size(); ++i) {
      const auto& t = truth[i];
      const auto& b = bounds.nodes[i].bounds;
      const double excess = std::max(b.lower - t.theta, t.theta - b.upper);
      worst = std::max(worst, excess);
      if (excess > 1e-6) ++outside;
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t.s, t.x, t.y, t.theta, b.lower,
                    b.upper);
      csv << line;
    }
    const auto out_path = args.get("-o") ? args.get("-o") : args.get("--output");
    if (out_path) {
      io::refuse_output_equal_to_input(*out_path, {args.require("--table"), plan ? *args.get("--plan") : args.require("--path")});
      io::write_text_atomically(*out_path, csv.str());
    } else {
      std::cout << csv.str();
    }
    const auto fin = bounds.final_bounds();
    std::fprintf(stderr,
                 "pullbounds-simulate %s contact %ld %s %s: %zu segments, %.4f m, final theta %.6f in [%.6f, %.6f] "
                 "rad (width %.3f deg), %d of %zu nodes outside the bounds by > 1e-6 rad (worst excess %.3g rad)\n",
                 object.name.c_str(), k, curves.class_key.c_str(), spec.to_string().c_str(), path.size(),
                 truth.back().s, truth.back().theta, fin.lower, fin.upper, fin.width() * 180.0 / kPi, outside,
                 truth.size(), worst);
    if (plan) {
      // The plan's guaranteed bounds were propagated by the planner from the
      // same table; a replay with the same rates reproduces them.
      double gap = 0.0;
      for (size_t i = 0; i < bounds.nodes.size() && i < plan->lower.size(); ++i)
        gap = std::max({gap, std::abs(bounds.nodes[i].bounds.lower - plan->lower[i]),
                        std::abs(bounds.nodes[i].bounds.upper - plan->upper[i])});
      std::fprintf(stderr, "pullbounds-simulate: replayed %s: bounds within %.3g rad of the plan's guaranteed ones\n",
                   args.get("--plan")->c_str(), gap);
    }
    return 0;
  });
}
