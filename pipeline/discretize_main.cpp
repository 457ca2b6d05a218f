// pullbounds-discretize CONFIG -o FILE.h5
// Writes every object's outline, support points, CoP rule, contacts and CoPs.
#include "io/atomic_output.h"
#include "cli.h"
#include "config/config.h"
#include "model/object_model.h"
#include "table/discretization_file.h"

#include <iostream>

namespace {
const char* kUsage =
    "usage: pullbounds-discretize CONFIG.yaml -o OUT.h5\n"
    "  Discretizes every object of the config (grid + outline at the object's spacing).";
}

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-discretize", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv, {"-o", "--output"}, {});
    if (args.positionals().size() != 1) throw cli::UsageError("expected exactly one CONFIG");
    const std::string out = args.output();
    io::refuse_output_equal_to_input(out, args.positionals());
    io::AtomicOutput::check_target(out);
    const config::Config cfg = config::load_config(args.positionals()[0]);
    cli::print_advisories("pullbounds-discretize", config::advisories(cfg, args.positionals()[0]));
    const auto models = model::build_models(cfg);
    table::write_discretization(cfg, models, out);
    size_t points = 0, contacts = 0;
    for (const auto& m : models) {
      points += m.support.size();
      contacts += m.spec.contacts.size();
    }
    std::cout << "pullbounds-discretize: " << models.size() << " objects, " << contacts << " contacts, "
              << points << " support points -> " << out << "\n";
    return 0;
  });
}
