#include "io/atomic_output.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace pullbounds::io {
namespace fs = std::filesystem;

namespace {
constexpr const char* kTempMarker = ".pullbounds-tmp.";
constexpr size_t kMaxNameInPrefix = 200;
constexpr int kCreateAttempts = 8;

// Live temporaries, for the signal handler: fixed storage, no allocation and
// only async-signal-safe calls (unlink, signal, raise) in the handler.
constexpr int kMaxLive = 16;
constexpr size_t kMaxPath = 4096;
char g_live[kMaxLive][kMaxPath];
volatile sig_atomic_t g_live_used[kMaxLive];

extern "C" void remove_temporaries_and_die(int sig) {
  for (int i = 0; i < kMaxLive; ++i)
    if (g_live_used[i]) ::unlink(g_live[i]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_handlers_once() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // keep nohup's choice
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_die;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

int register_live(const std::string& path) {
  if (path.size() >= kMaxPath) return -1;
  for (int i = 0; i < kMaxLive; ++i)
    if (!g_live_used[i]) {
      std::memcpy(g_live[i], path.c_str(), path.size() + 1);
      g_live_used[i] = 1;
      return i;
    }
  return -1;  // more than kMaxLive at once: the destructor still removes it
}

void unregister_live(const std::string& path) {
  for (int i = 0; i < kMaxLive; ++i)
    if (g_live_used[i] && path == g_live[i]) g_live_used[i] = 0;
}

// The temporaries' name prefix for a target file name: long names are cut so
// that PREFIX + PID + "." + 16 hex digits fits a file name (255 bytes).
std::string temp_prefix(const std::string& name) {
  return "." + (name.size() > kMaxNameInPrefix ? name.substr(0, kMaxNameInPrefix) : name) + kTempMarker;
}

// 64 unpredictable bits as 16 hex digits (the temporaries' names).
std::string random_suffix() {
  uint64_t r = 0;
  if (::getrandom(&r, sizeof r, 0) != static_cast<ssize_t>(sizeof r)) {
    // No entropy source: time and address bits (the name is still exclusive).
    r = static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
        reinterpret_cast<uintptr_t>(&r);
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(r));
  return buf;
}

// Leftover temporaries of `target` from processes that no longer exist.
void remove_stale_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = temp_prefix(target.filename().string());
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::string pid_text = rest.substr(0, rest.find('.'));
    if (pid_text.empty() || pid_text.size() > 10 || pid_text.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const long pid = std::stol(pid_text);
    if (pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;  // still running
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;  // best effort for directories
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

bool AtomicOutput::check_target(const std::string& target, Kind kind) {
  if (target.empty()) throw std::invalid_argument("output path is empty");
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);  // follows symbolic links
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    if (fs::is_directory(st)) throw std::invalid_argument(target + ": is a directory, not an output file");
    if (kind == Kind::Seekable)
      throw std::invalid_argument(target + ": not a regular file (an HDF5 output must be a regular file)");
    return true;
  }
  return false;
}

AtomicOutput::AtomicOutput(std::string target, Kind kind) : target_(std::move(target)) {
  if (check_target(target_, kind)) {
    through_ = true;  // a device or FIFO (or a link to one): written through, never replaced
    temp_ = target_;
    return;
  }
  std::error_code ec;
  fs::path path(target_);
  // A symbolic link to a regular file: the file it names is the output. A
  // dangling one is refused: following it would let whoever planted it
  // choose where this process creates a file.
  if (fs::is_symlink(fs::symlink_status(path, ec)) && !fs::exists(fs::status(path, ec)))
    throw std::invalid_argument(target_ + ": a symbolic link to a file that does not exist (" +
                                fs::read_symlink(path, ec).string() + "): refused; remove the link or create the file");
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path resolved = fs::weakly_canonical(path, ec);
    if (ec) throw std::runtime_error(target_ + ": cannot resolve the symbolic link: " + ec.message());
    path = resolved;
  }
  target_ = path.string();
  const fs::path dir = path.parent_path();
  if (!dir.empty()) fs::create_directories(dir);
  remove_stale_temporaries(path);
  install_handlers_once();
  // Created here, exclusively and without following a link, under a name no
  // one can predict: a link or file planted beside the target is never
  // written through (commit() checks the file is still this one).
  const std::string prefix = temp_prefix(path.filename().string()) + std::to_string(::getpid()) + ".";
  for (int attempt = 0; attempt < kCreateAttempts && temp_.empty(); ++attempt) {
    const std::string candidate = (dir / (prefix + random_suffix())).string();
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      throw std::runtime_error(candidate + ": cannot create the temporary output: " + std::strerror(errno));
    }
    struct stat st {};
    ::fstat(fd, &st);
    ::close(fd);
    device_ = st.st_dev;
    inode_ = st.st_ino;
    temp_ = candidate;
  }
  if (temp_.empty()) throw std::runtime_error(target_ + ": cannot create a temporary beside it");
  register_live(temp_);
}

AtomicOutput::~AtomicOutput() {
  if (through_ || committed_) return;
  std::remove(temp_.c_str());
  unregister_live(temp_);
}

void AtomicOutput::commit() {
  if (through_) {
    committed_ = true;
    return;
  }
  struct stat st {};
  if (::lstat(temp_.c_str(), &st) != 0)
    throw std::runtime_error(temp_ + ": the output was not written: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode) || st.st_dev != device_ || st.st_ino != inode_)
    throw std::runtime_error(temp_ + ": the temporary output was replaced by another file: not committed");
  fsync_path(temp_, O_RDONLY);
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + temp_ + " to " + target_ + ": " + std::strerror(errno));
  unregister_live(temp_);
  committed_ = true;
  const fs::path dir = fs::path(target_).parent_path();
  fsync_path(dir.empty() ? "." : dir.string(), O_RDONLY | O_DIRECTORY);
}

void write_text(const std::string& path, const std::string& text, bool follow_links) {
  const int flags = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | (follow_links ? 0 : O_NOFOLLOW);
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : EIO;
      ::close(fd);
      throw std::runtime_error(path + ": write failed: " + std::strerror(e));
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
}

void write_text_atomically(const std::string& path, const std::string& text) {
  AtomicOutput out(path, AtomicOutput::Kind::Stream);
  // Written through (a device, a FIFO: the target itself) or into the
  // temporary this process created, never through a link planted there.
  write_text(out.temporary_path(), text, /*follow_links=*/out.writes_through());
  out.commit();
}

void refuse_output_equal_to_input(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (!fs::exists(output, ec)) return;
  for (const auto& in : inputs) {
    std::error_code e2;
    if (fs::exists(in, e2) && fs::equivalent(output, in, e2) && !e2)
      throw std::invalid_argument(output + ": is also an input (" + in + "); write the output elsewhere");
  }
}

}  // namespace pullbounds::io
