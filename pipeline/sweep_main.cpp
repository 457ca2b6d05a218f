// pullbounds-sweep CONFIG -o SWEEP.h5 [--shard k/n] [--threads T]
#include "io/atomic_output.h"
#include "cli.h"
#include "config/config.h"
#include "model/object_model.h"
#include "progress.h"
#include "sweep/sweep.h"
#include "sweep/sweep_summary.h"
#include "table/sweep_file.h"

#include <omp.h>

#include <iostream>

namespace {
const char* kUsage =
    "usage: pullbounds-sweep CONFIG.yaml -o SWEEP.h5 [--shard k/n] [--threads T] [--quiet | --verbose]\n"
    "  Solves every (object, contact, class) over the dense rho grid (fit.check_factor x\n"
    "  the config's samples). --shard k/n runs tasks t with t % n == k (merge with\n"
    "  pullbounds-merge). Results are bit-identical at any thread count. T in 1..1024\n"
    "  (default: all cores); 1 <= n <= 100000. Progress: a line on a terminal, else a line per 10%\n"
    "  (or 30 s) once the run has taken 30 s; --quiet: the summary line only; --verbose: then one\n"
    "  line per task (points, LP evaluations, covering LPs, cells, unproven ends).\n"
    "  Exit 0: written; 1: bad input or failure (nothing written); 2: usage.";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-sweep", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"-o", "--output", "--shard", "--threads"}, {"--quiet", "--verbose"});
    if (args.has("--quiet") && args.has("--verbose")) throw cli::UsageError("--quiet and --verbose: give one");
    if (args.positionals().size() != 1) throw cli::UsageError("expected exactly one CONFIG");
    const std::string out = args.output();
    io::refuse_output_equal_to_input(out, args.positionals());
    io::AtomicOutput::check_target(out);
    sweep::Shard shard;
    if (auto s = args.get("--shard")) {
      try {
        shard = sweep::parse_shard(*s);
      } catch (const std::invalid_argument& e) {
        throw cli::UsageError(e.what());
      }
    }
    const int threads = args.threads(omp_get_max_threads());
    const config::Config cfg = config::load_config(args.positionals()[0]);
    cli::print_advisories("pullbounds-sweep", config::advisories(cfg, args.positionals()[0]));
    const auto models = model::build_models(cfg);
    cli::ProgressLine progress("pullbounds-sweep " + cfg.name, args.has("--quiet"));
    const sweep::SweepResult r =
        sweep::run_sweep(cfg, models, shard, threads,
                         [&](size_t d, size_t t) { progress.update(d, t); });
    table::write_sweep(cfg, r, out);
    const sweep::SweepSummary summary = sweep::summarize(r);
    progress.finish(summary.BriefReport() + ", shard " + shard.to_string() + " -> " + out);
    if (args.has("--verbose")) {
      // One line per task this shard ran, in task order (stderr, after the summary).
      const auto index = sweep::enumerate_tasks(cfg);
      for (size_t t = 0; t < r.tasks.size() && t < index.size(); ++t) {
        const auto& task = r.tasks[t];
        if (!task.done) continue;
        const auto& spec = cfg.objects[index[t].object];
        std::fprintf(stderr,
                     "pullbounds-sweep: %s contact %zu %s: %d points, %ld LP evaluations, %ld covering LPs, %zu cells "
                     "(%ld evaluations, %ld covering LPs), %zu outer cells, %ld unproven%s\n",
                     spec.name.c_str(), index[t].contact, cfg.classes[index[t].bound_class].key().c_str(),
                     task.n_points, task.evaluations, task.cover_lps, task.cells.size(), task.cell_evaluations,
                     task.cell_cover_lps, task.outer.size(), task.unproven + task.cell_unproven,
                     !task.status.empty() && task.status[0] == BoundStatus::InfeasibleClass ? " (empty class)" : "");
      }
    }
    if (summary.unproven > 0)
      cli::print_advisories("pullbounds-sweep",
                            {std::to_string(summary.point_unproven) + " point solves and " +
                             std::to_string(summary.unproven - summary.point_unproven) +
                             " cell node roots hit the covering's work limit: their ends are the bisector "
                             "bracket's (valid, loose)"});
    return 0;
  });
}
