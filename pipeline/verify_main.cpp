// pullbounds-verify TABLE...: runs the checks every loader runs (schema,
// required attributes, shapes, finite numbers, each fit proven on the safe
// side of its certified cells on whole intervals, upper >= lower) and reports
// per table. Exit 0 when every table is sound, 1 otherwise (one line per problem).
#include "cli.h"
#include "pullbounds/table.h"
#include "table/table_recompute.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

namespace {
const char* kUsage =
    "usage: pullbounds-verify TABLE.h5 [TABLE.h5 ...] [--recompute N|all [--seed S] [--threads T]]\n"
    "  Verifies each table as the C++ runtime and tools/read_table.py do when they load it:\n"
    "  schema version, required attributes (no defaults), shapes, finite numbers, and that every\n"
    "  fit is proven on the safe side of every certified cell on the whole interval (docs/theory.md §9, §11).\n"
    "  Prints 'TABLE: ok (...)' on stdout, or one line 'pullbounds-verify: error: TABLE: what failed' on\n"
    "  stderr. The content digest catches accidents only (anyone can recompute it after an edit);\n"
    "  --recompute re-derives N random samples and N random certified cells per table (or all) from\n"
    "  the geometry and config the table embeds: samples must match the sweep's tolerance (4 tol +\n"
    "  1e-9 |omega|), and point solves at both ends of each cell and 2 random rho inside must lie in\n"
    "  it. Prints what was compared and how long it took; any mismatch is an error.\n"
    "  Exit 0: all sound; 1: any problem; 2: usage.";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-verify", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"--recompute", "--seed", "--threads"}, {});
    if (args.positionals().empty()) throw cli::UsageError("expected at least one table");
    long recompute = 0;  // 0: none; -1: all
    if (const auto r = args.get("--recompute")) {
      if (*r == "all")
        recompute = -1;
      else
        recompute = args.integer("--recompute", 1, 100000000);
    }
    if (!recompute && (args.get("--seed") || args.get("--threads")))
      throw cli::UsageError("--seed and --threads go with --recompute");
    const long seed = args.integer("--seed", 0, 1000000000, 20261224);
    const int threads = args.threads(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    int bad = 0;
    for (const std::string& path : args.positionals()) {
      try {
        const Table t = Table::open(path);
        size_t curves = 0, cells = 0, outer = 0;
        for (const auto& o : t.objects())
          for (const auto& c : o.contacts)
            for (const auto& k : c.classes)
              if (k.feasible) {
                curves += 2;
                cells += 2 * k.cells.size();
                outer += 2 * k.outer_cells.size();
              }
        const std::string outer_text = outer ? " and " + std::to_string(outer) + " outer cells" : std::string();
        table::RecomputeReport report;
        double tolerance = 0.0;
        if (recompute != 0) {
          table::RecomputeOptions o;
          o.samples = o.cells = recompute;
          o.seed = static_cast<uint64_t>(seed);
          o.threads = threads;
          o.tolerance = tolerance = table::table_solver_tolerance(t);
          report = table::recompute_table(t, path, o);
          if (report.mismatches > 0)
            throw std::runtime_error(path + ": recomputation disagrees with the table at " +
                                     std::to_string(report.mismatches) + " places; first: " + report.problems.front());
        }
        std::printf("%s: ok (schema %d.%d, %zu fitted curves proven over %zu certified cells%s)\n", path.c_str(),
                    t.schema_major(), t.schema_minor(), curves, cells, outer_text.c_str());
        if (recompute != 0)
          std::printf("%s: recomputed %ld samples (max |delta| %.3g rad/m), %ld certified cells (%ld point solves, "
                      "none outside its cell: worst %.3g rad/m beyond, within the slack) and %ld empty classes "
                      "from the embedded geometry at tolerance %.3g rad/m in %.2f s: consistent\n",
                      path.c_str(), report.samples, report.worst_sample_delta, report.cells, report.point_solves,
                      std::max(0.0, report.worst_cell_excess), report.empty_classes, tolerance, report.seconds);
      } catch (const std::exception& e) {
        ++bad;
        std::fprintf(stderr, "pullbounds-verify: error: %s\n", e.what());
      }
    }
    return bad == 0 ? 0 : 1;
  });
}
