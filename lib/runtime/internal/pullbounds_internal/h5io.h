#pragma once
// Thin RAII layer over the HDF5 C API, shared by the runtime reader and the
// core writers so that both speak one codec. Not installed; never include it
// from a public header.
//
// Every failure throws std::runtime_error naming the file and the object path.
// Objects are written without modification times so that identical content
// gives bit-identical files.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pullbounds::h5 {

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  enum class Kind { File, Group, Dataset, Dataspace, Attribute, Plist, Datatype, Object };  // Object: H5Oopen
  Handle() = default;
  Handle(hid_t id, Kind kind) : id_(id), kind_(kind) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), kind_(o.kind_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  Kind kind_ = Kind::File;
};

// A node in a file: the file itself or a group, remembering its path for messages.
struct Node {
  hid_t id;
  std::string file;  // file path, for messages
  std::string path;  // object path inside the file, e.g. "/objects/rect1"
  std::string where(const std::string& child) const;
};

// HDF5's automatic error printing is off while any of our Files is open and
// restored, as the host had it, when the last one closes: our callers get
// one-line exceptions instead of HDF5's stack dumps, and a host process that
// uses HDF5 itself (h5py next to the Python module) keeps its own setting.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(QuietErrors&& other) noexcept : active_(other.active_) { other.active_ = false; }
  QuietErrors& operator=(QuietErrors&& other) noexcept;
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  void release();
  bool active_ = true;
};

class File {
 public:
  // A new file, built in memory; close() writes it to `path` (truncating,
  // refusing a symbolic link there) with every system call checked: a full
  // disk is one error naming the file, never a crash inside the library.
  // Without close() nothing is written.
  static File create(const std::string& path);
  static File open_read(const std::string& path);
  static File open_write(const std::string& path);  // read-write, existing file
  Node root() const { return Node{handle_.id(), path_, ""}; }
  const std::string& path() const { return path_; }
  void close();

 private:
  QuietErrors quiet_;  // first member: released after the handle is closed
  Handle handle_;
  std::string path_;
  bool in_memory_ = false;  // create(): the image is written by close()
};

// Writes a finished file image to `path` (O_NOFOLLOW, every write, fsync and
// close checked); throws H5Error naming the file.
void write_image(const std::string& path, const std::vector<char>& image);

// The file digest. Every file create() makes starts with a 512-byte HDF5
// user block holding "pullbounds-file-sha256 <64 hex>\n" over all the bytes
// after it, written by close() (and by close() after open_write). open_read
// checks it before HDF5 parses anything: HDF5 1.10 can crash on a damaged
// header (about 1 in 300 random single-bit flips of a table did), a
// mismatch is refused in one line instead. Files without a user block (the
// HDF5 signature at byte 0) are read as before.
// sign_file: (re)writes the digest of an existing file that has the user
// block, e.g. after a deliberate edit in a test; a file written before the
// digest (the HDF5 signature at byte 0) is left as it is; throws H5Error
// for anything else.
void sign_file(const std::string& path);
// The core driver's growth step for files built in memory (bytes).
inline constexpr size_t kImageIncrement = size_t{1} << 20;

// Groups: `create_group` returns an owning handle; keep it alive while writing below it.
Handle create_group(const Node& parent, const std::string& name);
Handle open_group(const Node& parent, const std::string& name);
bool exists(const Node& parent, const std::string& name);
std::vector<std::string> children(const Node& parent);  // sorted by name
// Throws H5Error naming the first link below `root` that is not a plain hard
// link (soft, external, user-defined) or the second path to an object already
// reached (a duplicate hard link: two names for one group or dataset).
void check_plain_links(const Node& root);

// Datasets of doubles or 32-bit ints, row-major, 1-D or 2-D (dims as given);
// compressed with deflate + shuffle when large enough to gain from it.
void write_doubles(const Node& parent, const std::string& name, const std::vector<double>& data,
                   const std::vector<hsize_t>& dims);
void write_ints(const Node& parent, const std::string& name, const std::vector<int32_t>& data,
                const std::vector<hsize_t>& dims);
void write_string_dataset(const Node& parent, const std::string& name, const std::string& text);

// Reads check the rank and, where given, the dims (0 = any); a mismatch throws
// naming the dataset and both shapes.
std::vector<double> read_doubles(const Node& parent, const std::string& name,
                                 std::vector<hsize_t>* dims_out = nullptr);
std::vector<int32_t> read_ints(const Node& parent, const std::string& name,
                               std::vector<hsize_t>* dims_out = nullptr);
std::string read_string_dataset(const Node& parent, const std::string& name);

// What a name holds, for the content digest's walk (table_digest.h).
enum class ValueClass { Group, Float, Integer, String, Other };
ValueClass child_class(const Node& parent, const std::string& name);
ValueClass attribute_class(const Node& node, const std::string& name);
std::vector<std::string> attribute_names(const Node& node);  // sorted by name

// Attributes on a node (file root or group).
void write_attr(const Node& node, const std::string& name, const std::string& value);
void write_attr(const Node& node, const std::string& name, int64_t value);
void write_attr(const Node& node, const std::string& name, double value);
bool has_attr(const Node& node, const std::string& name);
std::string read_attr_string(const Node& node, const std::string& name);
int64_t read_attr_int(const Node& node, const std::string& name);
double read_attr_double(const Node& node, const std::string& name);

}  // namespace pullbounds::h5
