#pragma once
// Progress reporting for long stages: a rewritten line (done/total, rate, ETA)
// on a terminal; elsewhere (a log, `make tables > log`), once a run has
// taken 30 s, one line at every further 10% or after 30 s without one, so
// that long runs are never silent; then one summary line. quiet: the summary line only. Called from one thread
// at a time.

#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace pullbounds::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::string label, bool quiet = false)
      : label_(std::move(label)), tty_(::isatty(2)), quiet_(quiet) {}
  void update(size_t done, size_t total) {
    if (quiet_ || total == 0) return;
    const double s = seconds();
    const double rate = s > 0 ? done / s : 0;
    const double eta = rate > 0 ? (total - done) / rate : 0;
    if (tty_) {
      std::fprintf(stderr, "\r%s: %zu/%zu tasks, %.1f tasks/s, ETA %.0f s   ", label_.c_str(), done, total, rate, eta);
      std::fflush(stderr);
      return;
    }
    // Not on a terminal: nothing in the first 30 s (short runs stay quiet, and
    // an error stays one line), then a line per further 10% or per 30 s.
    const size_t tenth = done * 10 / total;
    if (done < total && s >= 30.0 && (tenth > last_tenth_ || s - last_line_ >= 30.0)) {
      std::fprintf(stderr, "%s: %zu/%zu tasks (%zu%%), ETA %.0f s\n", label_.c_str(), done, total, done * 100 / total,
                   eta);
      std::fflush(stderr);
      last_tenth_ = tenth;
      last_line_ = s;
    }
  }
  void finish(const std::string& summary) {
    if (tty_ && !quiet_) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "%s: %s in %.2f s\n", label_.c_str(), summary.c_str(), seconds());
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string label_;
  bool tty_;
  bool quiet_;
  size_t last_tenth_ = 0;
  double last_line_ = 0.0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace pullbounds::cli
