#include "io/atomic_output.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace pullbounds::io {

AtomicOutput::AtomicOutput(std::string target)
    : target_(std::move(target)), temp_(target_ + ".tmp." + std::to_string(::getpid())) {
  const auto dir = std::filesystem::path(target_).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicOutput::commit() {
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + temp_ + " to " + target_ + ": " + std::strerror(errno));
  committed_ = true;
}

void write_text_atomically(const std::string& path, const std::string& text) {
  AtomicOutput out(path);
  {
    std::ofstream f(out.temporary_path());
    f << text;
    if (!f) throw std::runtime_error(out.temporary_path() + ": write failed");
  }
  out.commit();
}

}  // namespace pullbounds::io
