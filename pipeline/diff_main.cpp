// pullbounds-diff A.h5 B.h5 [--tol T]: exit 0 when equal within T, 3 when they differ, 1 on an error.
#include "cli.h"
#include "pullbounds/table_diff.h"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <iostream>

namespace {
const char* kUsage =
    "usage: pullbounds-diff A.h5 B.h5 [--tol T | --tolerance T] [--max-listed N] [--json]\n"
    "  Compares every number the runtime uses (rad/m): samples, fitted values, certified and outer\n"
    "  cells (cell bounds compared as functions of rho); lists object/contact/class/rho\n"
    "  beyond T (default 1e-9, in [0, 1e6] rad/m), at most N of them (0..1000000, default 50).\n"
    "  --json: one JSON object instead: {compared, beyond, max_delta (rad/m), tolerance, differences:\n"
    "  [{where, a, b, delta}]} (at most N differences; structural ones with a, b null, delta \"inf\").\n"
    "  Exit 0: equal within T; 3: different; 1: unreadable or bad input; 2: usage.";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-diff", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"--tol", "--tolerance", "--max-listed"}, {"--json"});
    if (args.positionals().size() != 2) throw cli::UsageError("expected two tables");
    if (args.get("--tol") && args.get("--tolerance")) throw cli::UsageError("give --tol or --tolerance, not both");
    const double tol = args.number(args.get("--tolerance") ? "--tolerance" : "--tol", 0.0, 1e6, "rad/m", 1e-9);
    const long listed = args.integer("--max-listed", 0, 1000000, 50);
    const Table a = Table::open(args.positionals()[0]);
    const Table b = Table::open(args.positionals()[1]);
    const TableDiffReport r = diff_tables(a, b, tol, static_cast<size_t>(std::max(0L, listed)));
    if (args.has("--json")) {
      auto num = [](double v) { return std::isfinite(v) ? cli::json_number(v) : std::string("null"); };
      std::string js = "{\"compared\":" + std::to_string(r.compared) + ",\"beyond\":" +
                       std::to_string(r.beyond_count) + ",\"max_delta\":" +
                       (std::isfinite(r.max_delta) ? cli::json_number(r.max_delta) : std::string("\"inf\"")) +
                       ",\"tolerance\":" + cli::json_number(tol) + ",\"units\":\"rad/m\",\"differences\":[";
      for (size_t i = 0; i < r.beyond.size(); ++i) {
        const auto& d = r.beyond[i];
        js += std::string(i ? "," : "") + "{\"where\":" + cli::json_string(d.where) + ",\"a\":" + num(d.a) +
              ",\"b\":" + num(d.b) + ",\"delta\":" +
              (std::isfinite(d.delta) ? cli::json_number(d.delta) : std::string("\"inf\"")) + "}";
      }
      std::printf("%s]}\n", js.c_str());
      return r.beyond_count == 0 ? 0 : 3;
    }
    for (const auto& d : r.beyond)
      std::printf("%s: %.17g vs %.17g (|delta| = %.3g)\n", d.where.c_str(), d.a, d.b, d.delta);
    if (r.beyond_count > r.beyond.size()) std::printf("... and %zu more\n", r.beyond_count - r.beyond.size());
    std::printf("pullbounds-diff: %zu numbers compared, %zu beyond tol %.3g, max |delta| %.3g rad/m\n", r.compared,
                r.beyond_count, tol, r.max_delta);
    return r.beyond_count == 0 ? 0 : 3;
  });
}
