// pullbounds-fit CONFIG SWEEP.h5 -o TABLE.h5 [--threads T]
#include "io/atomic_output.h"
#include "cli.h"
#include "config/config.h"
#include "pullbounds_internal/h5io.h"
#include "model/object_model.h"
#include "progress.h"
#include "table/sweep_file.h"
#include "table/table_writer.h"
#include "pullbounds/table.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table_diff.h"

#include <omp.h>
#include <stdlib.h>
#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <vector>
#include <filesystem>
#include <fstream>
#include <optional>

namespace {
const char* kUsage =
    "usage: pullbounds-fit CONFIG.yaml SWEEP.h5 -o TABLE.h5 [--threads T] [--quiet]\n"
    "  Fits Fourier series to every bound curve of a complete sweep (fit.method:\n"
    "  conservative or least_squares), checks them on the dense grid and writes the\n"
    "  versioned table (tables/SCHEMA.md) atomically. T in 1..1024 (default: all cores).\n"
    "  --quiet: no progress, the summary line only.\n"
    "  A table whose every number and embedded config equal those of the existing TABLE.h5 is\n"
    "  not rewritten: TABLE.h5 is kept and its modification time updated (a rebuild of unchanged\n"
    "  tables leaves a git checkout clean).\n"
    "  Exit 0: written or unchanged; 1: bad input, an unproven fit or failure (nothing written); 2: usage.";

// A private scratch folder (mkdtemp: unpredictable name, mode 0700),
// removed with everything in it when this goes out of scope.
class ScratchDir {
 public:
  ScratchDir() {
    std::string t = (std::filesystem::temp_directory_path() / "pullbounds-fit.XXXXXX").string();
    if (!mkdtemp(t.data())) throw std::runtime_error("cannot create a scratch folder in " + t);
    path_ = t;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The existing output as a table, if it is one that loads (anything else is
// simply replaced).
std::optional<pullbounds::Table> existing_table(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  try {
    return pullbounds::Table::open(path);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The certified curves' gaps to the samples (rad/m): certified_upper -
// omega_hi and omega_lo - certified_lower over every sample of every feasible
// curve, the tightness that matters (the propagation integrates these), as
// "median M, p95 P". Computed from the written table, as every reader sees it.
std::string certified_gap(const pullbounds::Table& t) {
  std::vector<double> gaps;
  for (const auto& o : t.objects())
    for (const auto& c : o.contacts)
      for (const auto& b : c.classes) {
        if (!b.feasible) continue;
        const pullbounds::BoundPropagator p(b);
        for (size_t i = 0; i < c.rho.size(); ++i) {
          gaps.push_back(p.certified_upper().value(c.rho[i]) - b.omega_hi[i]);
          gaps.push_back(b.omega_lo[i] - p.certified_lower().value(c.rho[i]));
        }
      }
  if (gaps.empty()) return "no feasible curve";
  std::sort(gaps.begin(), gaps.end());
  char b[96];
  std::snprintf(b, sizeof b, "median %.3g, p95 %.3g rad/m", gaps[gaps.size() / 2], gaps[gaps.size() * 95 / 100]);
  return b;
}

// Puts the finished table at `from` in place of `target` with the stage's
// output rules (atomic, a link followed, the old output intact on failure):
// the same bytes write_table would have written there (the image does not
// depend on its path), without fitting again.
void install_table(const std::string& from, const std::string& target) {
  std::ifstream in(from, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  std::vector<char> image(size > 0 ? static_cast<size_t>(size) : 0);
  if (size <= 0 || !in.seekg(0) || !in.read(image.data(), size))
    throw std::runtime_error(from + ": cannot read the new table back");
  pullbounds::io::AtomicOutput out(target);
  pullbounds::h5::write_image(out.temporary_path(), image);
  out.commit();
}

bool same_table(const pullbounds::Table& a, const pullbounds::Table& b) {
  return a.config_text() == b.config_text() && a.schema_major() == b.schema_major() &&
         a.schema_minor() == b.schema_minor() && pullbounds::diff_tables(a, b, 0.0, 1).beyond_count == 0;
}
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-fit", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"-o", "--output", "--threads"}, {"--quiet"});
    if (args.positionals().size() != 2) throw cli::UsageError("expected CONFIG and SWEEP");
    const std::string out = args.output();
    io::refuse_output_equal_to_input(out, args.positionals());
    io::AtomicOutput::check_target(out);
    const int threads = args.threads(omp_get_max_threads());
    const config::Config cfg = config::load_config(args.positionals()[0]);
    const auto sweep = table::read_sweep(args.positionals()[1], cfg);
    const auto models = model::build_models(cfg);
    cli::ProgressLine progress("pullbounds-fit " + cfg.name, args.has("--quiet"));
    const auto report = [&](size_t done, size_t total) { progress.update(done, total); };
    const fit::SweepFits fits = fit::fit_sweep(cfg, sweep, threads, report);
    const fit::FitSummary& s = fits.summary;
    bool unchanged = false;
    std::optional<Table> written;  // the new table as every reader loads it (for the certified gap)
    if (const std::optional<Table> old = existing_table(out)) {
      const ScratchDir scratch;
      const std::string fresh = scratch.path() + "/table.h5";
      table::write_table(cfg, models, sweep, fits, fresh);
      written = Table::open(fresh);
      unchanged = same_table(*old, *written);
      if (unchanged) {
        if (utimensat(AT_FDCWD, out.c_str(), nullptr, 0) != 0)
          throw std::runtime_error(out + ": unchanged, but its modification time cannot be updated");
      } else {
        install_table(fresh, out);
      }
    } else {
      table::write_table(cfg, models, sweep, fits, out);
      written = Table::open(out);
    }
    const std::string gap = certified_gap(*written);
    progress.finish(s.BriefReport() + "; certified curves' gap to the samples " + gap + " -> " + out +
                    (unchanged ? " (unchanged: every number and the config equal the existing table's; kept)" : ""));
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
