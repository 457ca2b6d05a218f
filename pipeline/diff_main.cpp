// pullbounds-diff A.h5 B.h5 [--tol T]: exit 0 when equal within T, 3 when they differ, 1 on an error.
#include "cli.h"
#include "pullbounds/table_diff.h"

#include <cstdio>
#include <algorithm>
#include <iostream>

namespace {
const char* kUsage =
    "usage: pullbounds-diff A.h5 B.h5 [--tol T] [--max-listed N]\n"
    "  Compares every sample and fitted value (rad/m); lists object/contact/class/rho\n"
    "  beyond T (default 1e-9, in [0, 1e6] rad/m), at most N of them (0..1000000, default 50).\n"
    "  Exit 0: equal within T; 3: different; 1: unreadable or bad input; 2: usage.";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-diff", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"--tol", "--max-listed"}, {});
    if (args.positionals().size() != 2) throw cli::UsageError("expected two tables");
    const double tol = args.number("--tol", 0.0, 1e6, "rad/m", 1e-9);
    const long listed = args.integer("--max-listed", 0, 1000000, 50);
    const Table a = Table::open(args.positionals()[0]);
    const Table b = Table::open(args.positionals()[1]);
    const TableDiffReport r = diff_tables(a, b, tol, static_cast<size_t>(std::max(0L, listed)));
    for (const auto& d : r.beyond)
      std::printf("%s: %.17g vs %.17g (|delta| = %.3g)\n", d.where.c_str(), d.a, d.b, d.delta);
    if (r.beyond_count > r.beyond.size()) std::printf("... and %zu more\n", r.beyond_count - r.beyond.size());
    std::printf("pullbounds-diff: %zu numbers compared, %zu beyond tol %.3g, max |delta| %.3g rad/m\n", r.compared,
                r.beyond_count, tol, r.max_delta);
    return r.beyond_count == 0 ? 0 : 3;
  });
}
