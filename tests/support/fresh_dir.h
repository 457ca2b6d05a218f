#pragma once
// An empty scratch directory for one test: TMPDIR/pullbounds_NAME_PID,
// removed and recreated on each call.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace pullbounds::test {

inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("pullbounds_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace pullbounds::test
