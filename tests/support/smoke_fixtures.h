#pragma once
// Shared by the pipeline tests: the smoke config, its models and its sweep
// (ctest's smoke_sweep_fixture writes it once per run with pullbounds-sweep,
// PULLBOUNDS_SMOKE_SWEEP; run by hand, the binary computes it), a scratch
// path per process and a file's bytes.

#include "config/config.h"
#include "model/object_model.h"
#include "sweep/sweep.h"
#include "table/sweep_file.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

namespace pullbounds::testing::smoke_fixtures {

namespace fs = std::filesystem;

inline const config::Config& smoke() {
  static const config::Config cfg = config::load_config(std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/smoke.yaml");
  return cfg;
}

inline const std::vector<model::ObjectModel>& models() {
  static const auto m = model::build_models(smoke());
  return m;
}

// The smoke sweep at 2 threads: ctest's smoke_sweep_fixture writes it once
// per run with pullbounds-sweep (PULLBOUNDS_SMOKE_SWEEP); without it (the
// binary run by hand) it is computed here. A file of another config is refused.
inline const sweep::SweepResult& full_sweep() {
  static const auto r = [] {
    const char* path = std::getenv("PULLBOUNDS_SMOKE_SWEEP");
    if (!path || !fs::exists(path)) return sweep::run_sweep(smoke(), models(), sweep::Shard{}, 2);
    return table::read_sweep(path, smoke());
  }();
  return r;
}

inline fs::path tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pullbounds_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

inline std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace pullbounds::testing::smoke_fixtures
