// pullbounds-report: the paper's Table I (distance to convergence) from bound
// tables: reports/table1.md, table1.csv and the per-configuration
// convergence.csv (a stable interface: columns as docs/experiments.md documents).
#include "cli.h"
#include "experiments/table1.h"
#include "io/atomic_output.h"
#include "pullbounds/table.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <omp.h>

namespace {
const char* kUsage =
    "usage: pullbounds-report [LABEL=]TABLE.h5 ... --out-dir DIR [--threshold 0.02] [--threads T]\n"
    "                         [--families A,B,...]\n"
    "  Distance to convergence (m) from rho = 90 deg to 1 deg for every object x contact x class x\n"
    "  bound of the tables, from the sampled curves (linear interpolation) and from the Fourier fits.\n"
    "  Families: objects named NAME_NN form family NAME; other objects form family LABEL (default:\n"
    "  the table's config name in capitals, e.g. MIT); rows in --families order, then first\n"
    "  appearance. Writes DIR/table1.md, DIR/table1.csv (family,class,bound,mean,std,n,...) and\n"
    "  DIR/convergence.csv (one row per configuration, flag = 1 where fits and samples differ by\n"
    "  more than the threshold). Threshold in [0, 10] (relative); T in 1..1024.\n"
    "  Exit 0: written; 1: bad input or failure; 2: usage.";

}  // namespace

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-report", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"--out-dir", "--threshold", "--threads", "--families"}, {});
    if (args.positionals().empty()) throw cli::UsageError("give at least one table");
    const std::string dir = args.require("--out-dir");
    const double threshold = args.number("--threshold", 0.0, 10.0, "", 0.02);
    if (!(threshold > 0)) throw cli::UsageError("--threshold must be > 0");
    omp_set_num_threads(args.threads(omp_get_max_threads()));
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Table> tables;
    std::vector<std::string> labels;
    for (const std::string& p : args.positionals()) {
      const auto eq = p.find('=');
      const std::string path = eq == std::string::npos ? p : p.substr(eq + 1);
      tables.push_back(Table::open(path));
      std::string label = eq == std::string::npos ? tables.back().config_name() : p.substr(0, eq);
      if (eq == std::string::npos)
        std::transform(label.begin(), label.end(), label.begin(), [](unsigned char c) { return std::toupper(c); });
      labels.push_back(label);
    }
    std::vector<experiments::TableSource> sources;
    for (size_t i = 0; i < tables.size(); ++i) sources.push_back({&tables[i], labels[i]});
    experiments::Table1 t1 = experiments::compute_table1(sources, {}, threshold);
    if (auto order = args.get("--families")) {
      std::vector<std::string> wanted;
      std::stringstream ss(*order);
      for (std::string f; std::getline(ss, f, ',');) {
        if (std::find(t1.families.begin(), t1.families.end(), f) == t1.families.end())
          throw cli::UsageError("--families: no family '" + f + "' in the tables");
        wanted.push_back(f);
      }
      for (const auto& f : t1.families)
        if (std::find(wanted.begin(), wanted.end(), f) == wanted.end()) wanted.push_back(f);
      t1.families = wanted;
    }
    std::filesystem::create_directories(dir);
    io::write_text_atomically(dir + "/table1.md", experiments::table1_markdown(t1));
    io::write_text_atomically(dir + "/table1.csv", experiments::table1_csv(t1));
    io::write_text_atomically(dir + "/convergence.csv", experiments::configurations_csv(t1));
    int flagged = 0, flagged_certified = 0;
    for (const auto& c : t1.configurations) {
      flagged += c.flagged ? 1 : 0;
      flagged_certified += c.flagged_certified ? 1 : 0;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr,
                 "pullbounds-report: %zu families, %zu (configuration, class, bound) distances, %d flagged from the "
                 "fits and %d from the certified curves (> %.0f%% from the samples) -> %s/table1.md in %.1f s\n",
                 t1.families.size(), t1.configurations.size(), flagged, flagged_certified, 100 * threshold,
                 dir.c_str(), seconds);
    return 0;
  });
}
