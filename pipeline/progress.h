#pragma once
// Progress reporting for long stages: a rewritten line (done/total, rate, ETA)
// on a terminal, a single summary line otherwise. Called from one thread at a time.

#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace pullbounds::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::string label) : label_(std::move(label)), tty_(::isatty(2)) {}
  void update(size_t done, size_t total) {
    if (!tty_) return;
    const double s = seconds();
    const double rate = s > 0 ? done / s : 0;
    const double eta = rate > 0 ? (total - done) / rate : 0;
    std::fprintf(stderr, "\r%s: %zu/%zu tasks, %.1f tasks/s, ETA %.0f s   ", label_.c_str(), done, total, rate, eta);
    std::fflush(stderr);
  }
  void finish(const std::string& summary) {
    if (tty_) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "%s: %s in %.2f s\n", label_.c_str(), summary.c_str(), seconds());
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace pullbounds::cli
