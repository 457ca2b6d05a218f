// pullbounds-outer: the discretisation error of a config's inner bounds (docs/theory.md
// §10): inner and outer (continuous object) intervals at a subsample of the
// rho grid, as CSV, and a markdown summary per family and class.
#include "cli.h"
#include "config/config.h"
#include "experiments/discretization_error.h"
#include "io/atomic_output.h"
#include "progress.h"

#include <fstream>
#include <iostream>
#include <omp.h>

namespace {
const char* kUsage =
    "usage: pullbounds-outer CONFIG.yaml -o OUT.csv [--summary OUT.md] [--every K] [--threads N]\n"
    "                        [--outer-tolerance T] [--label NAME]\n"
    "  For every object x contact x class of the config and every K-th rho of its grid (default 10):\n"
    "  the inner interval (the config's discrete support, docs/theory.md §3-§4) and the outer interval of the\n"
    "  continuous object (docs/theory.md §10), one CSV row each: object,family,contact,class,rho,status,omega_lo,\n"
    "  omega_hi,outer_status,outer_lo,outer_hi,outer_evaluations,outer_seconds (rad, rad/m, s).\n"
    "  --summary: per family and class the median and 95th percentile of outer width - inner width\n"
    "  (rad/m and relative), markdown. Families: objects named NAME_NN form NAME, others LABEL\n"
    "  (default: the config name in capitals). K in 1..100000, T in [1e-12, 1e-2] rad/m (default\n"
    "  1e-6), N in 1..1024 (default: all cores). Prints the summary; progress on stderr.\n"
    "  Exit 0: written; 1: bad input or failure; 2: usage.";

void progress(size_t done, size_t total, void* line) {
  static_cast<pullbounds::cli::ProgressLine*>(line)->update(done, total);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-outer", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"-o", "--output", "--summary", "--every", "--threads", "--outer-tolerance", "--label"},
                   {});
    if (args.positionals().size() != 1) throw cli::UsageError("give exactly one config");
    const std::string config_path = args.positionals()[0];
    const std::string out = args.output();
    io::refuse_output_equal_to_input(out, {config_path});
    const auto summary_path = args.get("--summary");
    if (summary_path) io::refuse_output_equal_to_input(*summary_path, {config_path, out});
    experiments::DiscretizationOptions o;
    o.every = static_cast<int>(args.integer("--every", 1, 100000, 10));
    o.threads = args.threads(omp_get_max_threads());
    o.outer_tolerance = args.number("--outer-tolerance", 1e-12, 1e-2, "rad/m", 1e-6);
    if (auto l = args.get("--label")) o.label = *l;
    const config::Config cfg = config::load_config(config_path);
    cli::ProgressLine line("pullbounds-outer");
    const auto rows = experiments::discretization_error(cfg, o, progress, &line);
    const auto summaries = experiments::summarize(rows);
    size_t failed = 0;
    for (const auto& r : rows) failed += r.outer_status == "failed" ? 1 : 0;
    auto write = [](const std::string& path, const std::string& text) { io::write_text_atomically(path, text); };
    write(out, experiments::discretization_csv(rows));
    const std::string md = experiments::discretization_markdown(summaries, "Discretisation error: " + cfg.name) +
                           experiments::table1_markdown(experiments::table1_from_rows(rows));
    if (summary_path) write(*summary_path, md);
    std::cout << md;
    line.finish(std::to_string(rows.size()) + " rows, " + std::to_string(failed) + " outer failures");
    return failed > 0 ? 1 : 0;
  });
}
