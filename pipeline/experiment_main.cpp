// pullbounds-experiment: the tabletop pulling experiment in simulation
// (docs/theory.md §7; the work is experiments::run_pulling_experiment).
#include "cli.h"
#include "experiments/pulling_experiment.h"
#include "io/atomic_output.h"
#include "progress.h"
#include "pullbounds/angles.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace {
const char* kUsage =
    "usage: pullbounds-experiment --table T.h5 --out-dir DIR [--object NAME] [--class fraction:0.25]\n"
    "                             [--trials 80] [--seed 2017] [--workspace 0.91,0.61] [--margin 0.1]\n"
    "                             [--distance 0.15,0.45] [--figure-trial I] [--rates certified|fits]\n"
    "                             [--goal-tolerance-deg T] [--feedback-every K --sensor-noise-deg S]\n"
    "  Start poses uniform in the workspace shrunk by the margin (m), goals at a uniform distance\n"
    "  in the given range (m) in a uniform direction (redrawn until inside), orientations uniform.\n"
    "  Plans over every contact, executes each plan in the simulator with a random distribution\n"
    "  of the class. Writes DIR/pulling.json (summary), DIR/pulling_trials.csv (one row per trial)\n"
    "  and DIR/pulling_trial.csv (every step of trial I). Limits: --trials 1..100000, --seed\n"
    "  0..2^53, --margin [0, 10] m, --workspace and --distance (0, 1000] m, I 0..trials-1.\n"
    "  --rates: what the guaranteed bounds integrate (pullbounds/propagation.h): certified\n"
    "  (default: the exact flow of the piecewise-linear bound under min(fit, cells)) or fits.\n"
    "  --goal-tolerance-deg T (0, 180]: plans must prove |theta - goal| <= T at the end (pulling a\n"
    "  straight approach into the goal where needed); pulling.json then has goal_tolerance.within.\n"
    "  --feedback-every K (1..100000) with --sensor-noise-deg S [0, 90]: each trial also runs closed\n"
    "  loop: every K segments the orientation is observed with |error| <= S (uniform, seeded), the\n"
    "  bounds become their intersection with observed +- S, and the rest is replanned;\n"
    "  pulling.json then has closed_loop (final_width_deg_mean, orientation_error_deg_mean, replans).\n"
    "  Exit 0: done, every simulated orientation inside its bounds; 3: some left them (the\n"
    "  goals are not met); 1: bad input or failure; 2: usage.";

}  // namespace

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-experiment", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv,
                   {"--table", "--object", "--class", "--trials", "--seed", "--workspace", "--margin", "--distance",
                    "--out-dir", "--figure-trial", "--rates", "--goal-tolerance-deg", "--feedback-every",
                    "--sensor-noise-deg"},
                   {});
    if (!args.positionals().empty()) throw cli::UsageError("unexpected argument " + args.positionals()[0]);
    const Table table = Table::open(args.require("--table"));
    const std::string dir = args.require("--out-dir");
    experiments::PullingExperimentOptions o;
    o.object = args.get("--object").value_or("");
    o.class_spelling = args.get("--class").value_or(o.class_spelling);
    o.trials = static_cast<int>(args.integer("--trials", 1, 100000, o.trials));
    const long seed = args.integer("--seed", 0, 1L << 53, static_cast<long>(o.seed));
    o.seed = static_cast<uint64_t>(seed);
    const auto wh = cli::parse_numbers(args.get("--workspace").value_or("0.91,0.61"), 2, "--workspace W,H", 1e-6,
                                       1000.0, "m");
    o.workspace = {wh[0], wh[1]};
    o.margin = args.number("--margin", 0.0, 10.0, "m", o.margin);
    const auto d = cli::parse_numbers(args.get("--distance").value_or("0.15,0.45"), 2, "--distance MIN,MAX", 0.0,
                                      1000.0, "m");
    o.min_distance = d[0];
    o.max_distance = d[1];
    o.figure_trial = static_cast<int>(args.integer("--figure-trial", 0, o.trials - 1, 0));
    const std::string rates = args.get("--rates").value_or("certified");
    if (rates != "certified" && rates != "fits")
      throw cli::UsageError("--rates '" + rates + "': must be certified or fits");
    o.planner.propagation.rates = rates == "fits" ? Rates::Fits : Rates::Certified;
    if (args.get("--goal-tolerance-deg"))
      o.planner.goal_tolerance = args.number("--goal-tolerance-deg", 1e-9, 180.0, "deg", 0.0) * kPi / 180.0;
    if (args.get("--feedback-every")) {
      o.feedback_every = static_cast<int>(args.integer("--feedback-every", 1, 100000, 0));
      if (!args.get("--sensor-noise-deg")) throw cli::UsageError("--feedback-every needs --sensor-noise-deg S");
    }
    if (args.get("--sensor-noise-deg")) {
      if (!args.get("--feedback-every")) throw cli::UsageError("--sensor-noise-deg needs --feedback-every K");
      o.sensor_noise = args.number("--sensor-noise-deg", 0.0, 90.0, "deg", 0.0) * kPi / 180.0;
    }
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(e.what());
    }
    cli::ProgressLine progress("pullbounds-experiment");
    const auto r = experiments::run_pulling_experiment(
        table, o, [&](int done, int total) { progress.update(static_cast<size_t>(done), static_cast<size_t>(total)); });
    progress.finish(std::to_string(r.planned) + " of " + std::to_string(r.trials.size()) + " trials planned, " +
                    std::to_string(r.violations) + " bound violations");
    std::filesystem::create_directories(dir);
    io::write_text_atomically(dir + "/pulling.json", experiments::pulling_json(r));
    io::write_text_atomically(dir + "/pulling_trials.csv", experiments::pulling_trials_csv(r));
    io::write_text_atomically(dir + "/pulling_trial.csv", experiments::pulling_figure_csv(r));
    std::cout << experiments::pulling_json(r);
    int closed_loop_violations = 0;
    for (const auto& t : r.trials) closed_loop_violations += t.closed_loop.violations;
    return r.violations == 0 && closed_loop_violations == 0 ? 0 : 3;
  });
}
