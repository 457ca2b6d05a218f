#pragma once
// Outputs appear complete or not at all, and nothing but the output is ever
// replaced.
//
// A regular file (or a path that does not exist yet) is written to a
// temporary beside the target (same file system), flushed to disk (fsync),
// then renamed over it, and the directory is synced. The temporary is named
//
//   DIR/.NAME.pullbounds-tmp.PID.RANDOM   (NAME cut to 200 bytes, RANDOM 16 hex digits)
//
// and created by the constructor exclusively (O_CREAT | O_EXCL | O_NOFOLLOW):
// nobody can plant a link there in advance, writers open it without
// following links (write_text, h5::write_image), and commit() refuses a
// temporary that is no longer the file created (a different inode, or not a
// regular file). A later run recognises leftovers: the constructor removes
// those of the same target whose process no longer exists (a kill -9 cannot
// clean up).
// SIGINT and SIGTERM remove the live temporaries, then end the process with
// the signal as usual; a destructor without commit() removes its temporary.
//
// A symbolic link is followed: its final target is the output (the link
// stays a link). A target that exists and is not a regular file (/dev/null,
// /dev/stdout, a FIFO) is never replaced: with Kind::Stream it is written
// through (temporary_path() is the target, commit() only checks the write);
// with Kind::Seekable (HDF5, which needs a regular file) it is refused.
//
// Not thread-safe: create and commit outputs from one thread.

#include <string>
#include <vector>

namespace pullbounds::io {

class AtomicOutput {
 public:
  enum class Kind { Seekable, Stream };
  explicit AtomicOutput(std::string target, Kind kind = Kind::Seekable);
  // The constructor's refusals (a directory; a special file for Seekable),
  // without creating anything: binaries call it before their long work.
  // Returns true when the target is a special file to be written through.
  static bool check_target(const std::string& target, Kind kind = Kind::Seekable);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();
  // Where to write: the temporary, or the target itself when written through.
  const std::string& temporary_path() const { return temp_; }
  const std::string& target_path() const { return target_; }
  bool writes_through() const { return through_; }
  void commit();  // throws std::runtime_error naming both paths on failure

 private:
  std::string target_;
  std::string temp_;
  bool through_ = false;
  bool committed_ = false;
  // The temporary as created (commit() checks it is still that file).
  unsigned long device_ = 0, inode_ = 0;
};

// Writes `text` to `path` with every write and the close checked (a full
// device is an error naming the file); follows a symbolic link at `path` only
// when `follow_links` (a target written through), else refuses it.
void write_text(const std::string& path, const std::string& text, bool follow_links);

// Writes `text` to `path` through an AtomicOutput of Kind::Stream (the
// directory is created): write_text into the temporary, then commit; throws
// std::runtime_error naming the file on failure, the old output intact.
void write_text_atomically(const std::string& path, const std::string& text);

// Throws std::invalid_argument "OUTPUT: is also an input (INPUT); write
// elsewhere" when `output` names the same file as any existing input
// (hard links and symbolic links included).
void refuse_output_equal_to_input(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace pullbounds::io
