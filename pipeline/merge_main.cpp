// pullbounds-merge CONFIG SHARD.h5... -o SWEEP.h5
#include "io/atomic_output.h"
#include "cli.h"
#include "config/config.h"
#include "sweep/sweep.h"
#include "table/sweep_file.h"

#include <iostream>

namespace {
const char* kUsage =
    "usage: pullbounds-merge CONFIG.yaml SHARD.h5 [SHARD.h5 ...] -o SWEEP.h5\n"
    "  Joins partial sweeps into exactly the file one unsharded run writes. The files must be\n"
    "  exactly shards 0..n-1 of one n-way run of CONFIG (any order): a shard of another config\n"
    "  (config_sha256), of another shard count, given twice, or missing is refused, naming it.\n"
    "  Exit 0: merged; 1: bad input; 2: usage.";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-merge", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"-o", "--output"}, {});
    if (args.positionals().size() < 2) throw cli::UsageError("expected CONFIG and at least one shard file");
    const std::string out = args.output();
    io::refuse_output_equal_to_input(out, args.positionals());
    io::AtomicOutput::check_target(out);
    const config::Config cfg = config::load_config(args.positionals()[0]);
    std::vector<sweep::SweepResult> shards;
    for (size_t i = 1; i < args.positionals().size(); ++i) shards.push_back(table::read_sweep(args.positionals()[i], cfg));
    // One build: shards of different commits may differ by more than the
    // tolerances, and the merged file would claim one commit for all.
    for (size_t i = 1; i < shards.size(); ++i)
      if (shards[i].git_commit != shards[0].git_commit)
        throw std::runtime_error(args.positionals()[i + 1] + ": written by commit " + shards[i].git_commit + ", " +
                                 args.positionals()[1] + " by " + shards[0].git_commit +
                                 ": merge shards of one build");
    std::vector<sweep::Shard> ids;
    for (const auto& sh : shards) ids.push_back(sh.shard);
    sweep::check_shard_set(ids, {args.positionals().begin() + 1, args.positionals().end()});
    const sweep::SweepResult merged = sweep::merge(shards);
    table::write_sweep(cfg, merged, out);
    std::cout << "pullbounds-merge: " << shards.size() << " shards -> " << out << "\n";
    return 0;
  });
}
