#pragma once
// Write-then-rename: outputs appear complete or not at all. The temporary
// lives beside the target (same file system, so rename is atomic) and is
// removed if commit() is never reached.

#include <string>

namespace pullbounds::io {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string target);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();
  const std::string& temporary_path() const { return temp_; }
  const std::string& target_path() const { return target_; }
  void commit();  // throws std::runtime_error naming both paths on failure

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
};

// Writes `text` to `path` through an AtomicOutput (the directory is created);
// throws std::runtime_error naming the file on failure.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace pullbounds::io
