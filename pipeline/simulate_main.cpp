// pullbounds-simulate: the true motion under one pressure distribution
// beside the guaranteed bounds of a table, along a path (a stable interface: flags and CSV columns as --help states).
#include "cli.h"
#include "io/atomic_output.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"
#include "simulate/pressure_distribution.h"
#include "simulate/true_motion.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {
const char* kUsage =
    "usage: pullbounds-simulate --table T.h5 --object O --contact K --class C --path PATH.csv\n"
    "                           --start x,y,theta [--distribution uniform|random:SEED|extreme:SEED]\n"
    "                           [--start-bounds LOWER,UPPER] [--tolerance TOL] [--rates certified|fits]\n"
    "                           [-o OUT.csv]\n"
    "  PATH.csv: one segment per line 'd,phi' (length m, world heading rad). --start: contact\n"
    "  position (m) and theta, the world angle of contact -> CoP (rad, docs/theory.md §2); the bounds start\n"
    "  at [theta, theta] unless --start-bounds. Writes CSV 's,x,y,theta_true,lower,upper' (m, m, m,\n"
    "  rad, rad, rad; one row per segment end, the start first) to OUT.csv or stdout, and one\n"
    "  summary line to stderr. Limits: segments <= 100 m, path <= 10000 m, |phi| <= 1000 rad,\n"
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
                    "--start-bounds", "--tolerance", "--rates", "-o", "--output"},
                   {});
    if (!args.positionals().empty()) throw cli::UsageError("unexpected argument " + args.positionals()[0]);
    const Table table = Table::open(args.require("--table"));
    const ObjectEntry& object = table.object(args.require("--object"));
    const long k = args.integer("--contact", 0, static_cast<long>(object.contacts.size()) - 1);
    const ContactEntry& contact = object.contacts[static_cast<size_t>(k)];
    const BoundCurves& curves = table.curves(object.name, static_cast<size_t>(k), args.require("--class"));
    if (!curves.feasible)
      throw EmptyClassError(table.path() + ": class '" + curves.class_key + "' is empty at contact " +
                               std::to_string(k) + " of '" + object.name + "' (docs/theory.md §3): nothing to simulate");
    const std::vector<Segment> path = read_path_csv(args.require("--path"));
    const auto start = cli::parse_numbers(args.require("--start"), 3, "--start x,y,theta", -1e4, 1e4, "m, m, rad");
    if (!(std::abs(start[2]) <= 1000.0)) throw cli::UsageError("--start theta must be in [-1000, 1000] rad");
    std::vector<double> sb = {start[2], start[2]};
    if (auto b = args.get("--start-bounds"))
      sb = cli::parse_numbers(*b, 2, "--start-bounds LOWER,UPPER", -1000.0, 1000.0, "rad");
    if (!(sb[0] <= start[2] && start[2] <= sb[1]))
      throw cli::UsageError("--start-bounds must contain the start theta (lower <= theta <= upper)");
    simulate::DistributionSpec spec;
    try {
      spec = simulate::DistributionSpec::parse(args.get("--distribution").value_or("uniform"));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--distribution ") + e.what());
    }
    const double tol = args.number("--tolerance", 1e-14, 1e-2, "rad", 1e-10);

    std::vector<geometry::Vec2> support;
    for (const Point2& p : object.support) support.emplace_back(p.x, p.y);
    const geometry::Vec2 cp(contact.contact.x, contact.contact.y), cop(contact.cop.x, contact.cop.y);
    const auto constraints = simulate::class_constraints(curves.class_key, cop, support.size());
    const simulate::PressureDistribution p = simulate::make_distribution(support, constraints, spec);
    const simulate::TrueMotion motion(support, p, cp, cop);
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
      io::refuse_output_equal_to_input(*out_path, {args.require("--table"), args.require("--path")});
      io::write_text_atomically(*out_path, csv.str());
    } else {
      std::cout << csv.str();
    }
    const auto fin = bounds.final_bounds();
    std::fprintf(stderr,
                 "pullbounds-simulate %s contact %ld %s %s: %zu segments, %.4f m, final theta %.6f in [%.6f, %.6f] "
                 "rad (width %.3f deg), %d of %zu nodes outside the bounds by > 1e-6 rad (worst excess %.3g rad)\n",
                 object.name.c_str(), k, curves.class_key.c_str(), spec.to_string().c_str(), path.size(),
                 truth.back().s, truth.back().theta, fin.lower, fin.upper, fin.width() * 180.0 / M_PI, outside,
                 truth.size(), worst);
    return 0;
  });
}
