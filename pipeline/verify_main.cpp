// pullbounds-verify TABLE...: runs the checks every loader runs (schema,
// required attributes, shapes, finite numbers, each fit proven on the safe
// side of its certified cells on whole intervals, upper >= lower) and reports
// per table. Exit 0 when every table is sound, 1 otherwise (one line per problem).
#include "cli.h"
#include "pullbounds/table.h"

#include <cstdio>

namespace {
const char* kUsage =
    "usage: pullbounds-verify TABLE.h5 [TABLE.h5 ...]\n"
    "  Verifies each table as the C++ runtime and tools/read_table.py do when they load it:\n"
    "  schema version, required attributes (no defaults), shapes, finite numbers, and that every\n"
    "  fit is proven on the safe side of every certified cell on the whole interval (SPEC 9, 11).\n"
    "  Prints 'TABLE: ok (...)' on stdout, or one line 'pullbounds-verify: error: TABLE: what failed' on\n"
    "  stderr. Exit 0: all sound; 1: any problem; 2: usage.";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-verify", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {}, {});
    if (args.positionals().empty()) throw cli::UsageError("expected at least one table");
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
                cells += 2 * (k.cell_rho.size() - 1);
                if (!k.outer_cell_rho.empty()) outer += 2 * (k.outer_cell_rho.size() - 1);
              }
        const std::string outer_text = outer ? " and " + std::to_string(outer) + " outer cells" : std::string();
        std::printf("%s: ok (schema %d.%d, %zu fitted curves proven over %zu certified cells%s)\n", path.c_str(),
                    t.schema_major(), t.schema_minor(), curves, cells, outer_text.c_str());
      } catch (const std::exception& e) {
        ++bad;
        std::fprintf(stderr, "pullbounds-verify: error: %s\n", e.what());
      }
    }
    return bad == 0 ? 0 : 1;
  });
}
