// pullbounds-fit CONFIG SWEEP.h5 -o TABLE.h5 [--threads T]
#include "io/atomic_output.h"
#include "cli.h"
#include "config/config.h"
#include "pullbounds_internal/sha256.h"
#include "model/object_model.h"
#include "progress.h"
#include "table/sweep_file.h"
#include "table/table_writer.h"

#include <omp.h>

#include <cstdio>

namespace {
const char* kUsage =
    "usage: pullbounds-fit CONFIG.yaml SWEEP.h5 -o TABLE.h5 [--threads T]\n"
    "  Fits Fourier series to every bound curve of a complete sweep (fit.method:\n"
    "  conservative or least_squares), checks them on the dense grid and writes the\n"
    "  versioned table (tables/SCHEMA.md) atomically. T in 1..1024 (default: all cores).\n"
    "  Exit 0: written; 1: bad input, an unproven fit or failure (nothing written); 2: usage.";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-fit", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"-o", "--output", "--threads"}, {});
    if (args.positionals().size() != 2) throw cli::UsageError("expected CONFIG and SWEEP");
    const std::string out = args.output();
    io::refuse_output_equal_to_input(out, args.positionals());
    io::AtomicOutput::check_target(out);
    const int threads = args.threads(omp_get_max_threads());
    const config::Config cfg = config::load_config(args.positionals()[0]);
    std::string sha;
    const auto sweep = table::read_sweep(args.positionals()[1], &sha);
    if (sha != io::sha256_hex(cfg.text))
      throw std::runtime_error(args.positionals()[1] + ": made from another config than " + cfg.path +
                               " (config_sha256 differs): rerun the sweep");
    const auto models = model::build_models(cfg);
    cli::ProgressLine progress("pullbounds-fit " + cfg.name);
    const auto s = table::write_table(cfg, models, sweep, out, threads,
                                      [&](size_t done, size_t total) { progress.update(done, total); });
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%d curves (%d in empty classes skipped), K <= %d, worst check error %.3g rad/m, %d over "
                  "tolerance -> %s",
                  s.curves, s.infeasible_curves, s.max_order_used, s.worst_error_check, s.over_tolerance, out.c_str());
    progress.finish(buf);
    if (s.over_tolerance > 0 && cfg.fit.method == config::FitMethod::Conservative)
      std::fprintf(stderr,
                   "pullbounds-fit: note: %d fits are further than fit.tolerance = %g rad/m from their samples even "
                   "at the highest order tried (K <= min(fit.max_order = %d, (rho samples - 1) / 2)). The table is still safe to use: every conservative fit is proven on the "
                   "safe side of its certified cells at every rho; those fits are only looser than asked (more rho "
                   "samples or a higher fit.max_order tighten them; a larger fit.tolerance accepts them).\n",
                   s.over_tolerance, cfg.fit.tolerance, cfg.fit.max_order);
    else if (cfg.fit.method == config::FitMethod::LeastSquares)
      std::fprintf(stderr,
                   "pullbounds-fit: warning: fit.method = least_squares: these fits are NOT guaranteed on the safe "
                   "side of the bounds; planners must not rely on them (use fit.method: conservative).\n");
    return 0;
  });
}
