#include "pullbounds_internal/h5io.h"
#include "pullbounds_internal/sha256.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace pullbounds::h5 {
namespace {

// Datasets smaller than this are stored compact (inside the object header):
// below it the chunk's index and filter messages cost about what deflate
// saves. A table curve's cell grid, kinds and statuses (~1,300 each on the
// MIT table, 800 at the least) are above it; its 201 samples are not.
constexpr hsize_t kMinElementsToCompress = 256;
// Integer datasets (statuses, kinds) are runs of a few values and compress
// from far fewer elements: a table curve's 201 sample statuses too.
constexpr hsize_t kMinIntegersToCompress = 64;
constexpr size_t kMaxCompactBytes = 48 * 1024;
// Largest dataset a reader accepts (the MIT table's largest holds ~3.7e6).
constexpr hsize_t kMaxDatasetElements = 100000000;
constexpr unsigned kDeflateLevel = 6;

std::mutex quiet_mutex;
int quiet_depth = 0;
H5E_auto2_t saved_func = nullptr;
void* saved_data = nullptr;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

std::string shape_string(const std::vector<hsize_t>& dims) {
  std::ostringstream os;
  os << "(";
  for (size_t i = 0; i < dims.size(); ++i) os << (i ? ", " : "") << dims[i];
  os << ")";
  return os.str();
}

// Groups in HDF5 1.8's format, their links kept in the group's object header
// (no B-tree, no local heap; any HDF5 >= 1.8 reads them, and the superblock
// keeps its version, 1, which has no checksum). Tracking the creation order is
// what selects that format under the earliest library bounds (File::create);
// the order is only recorded, never indexed, and readers list links by name.
// Up to 64 links stay in the header (the schema's groups have 2 to 15; a
// group with more, such as a config of 100 contacts, goes to HDF5 1.8's dense
// link storage, which reads the same). The first header chunk is sized for 10
// links of 12 characters, which also leaves room for the attributes of most
// groups (HDF5 puts a message into any free space, and each message that does
// not fit costs a continuation chunk): measured on the MIT table, the
// smallest of the estimates tried (4 to 20 links of 8 to 16 characters
// spread over 0.16 MB).
void compact_links(hid_t gcpl) {
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED);
  H5Pset_link_phase_change(gcpl, 64, 48);
  H5Pset_est_link_info(gcpl, 10, 12);
}

Handle dataset_create_plist(const std::vector<hsize_t>& dims, hsize_t min_to_compress) {
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), Handle::Kind::Plist);
  H5Pset_obj_track_times(plist.id(), false);
  H5Pset_dset_no_attrs_hint(plist.id(), true);  // a minimal object header: no dataset carries attributes
  hsize_t total = 1;
  for (hsize_t d : dims) total *= d;
  if (total >= min_to_compress && !dims.empty()) {
    std::vector<hsize_t> chunk(dims);
    // Chunk = whole dataset up to ~1 MiB of doubles per chunk along the first
    // axis; a matrix is chunked by column, so that shuffle and deflate see one
    // column at a time (a certificate's k0 and k1 differ in magnitude and in
    // how often they are zero: 27 kB less per certificate dataset on the MIT table).
    if (dims.size() == 2) chunk[1] = 1;
    const hsize_t row = std::accumulate(chunk.begin() + 1, chunk.end(), hsize_t{1}, std::multiplies<hsize_t>());
    const hsize_t max_rows = std::max<hsize_t>(1, (1u << 17) / std::max<hsize_t>(row, 1));
    chunk[0] = std::min(dims[0], max_rows);
    H5Pset_chunk(plist.id(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(plist.id());
    H5Pset_deflate(plist.id(), kDeflateLevel);
    H5Pset_fletcher32(plist.id());  // HDF5 verifies it on every read of a chunk
  }
  return plist;
}

template <typename T>
void write_array(const Node& parent, const std::string& name, const std::vector<T>& data,
                 const std::vector<hsize_t>& dims, hid_t file_type, hid_t mem_type) {
  hsize_t total = 1;
  for (hsize_t d : dims) total *= d;
  const hsize_t min_to_compress = std::is_integral<T>::value ? kMinIntegersToCompress : kMinElementsToCompress;
  const bool compact = total < min_to_compress && total * sizeof(T) <= kMaxCompactBytes && total > 0;
  if (total != data.size())
    fail(parent.where(name), "internal: data size " + std::to_string(data.size()) +
                                 " does not match shape " + shape_string(dims));
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
               Handle::Kind::Dataspace);
  Handle plist = dataset_create_plist(dims, min_to_compress);
  if (compact) H5Pset_layout(plist.id(), H5D_COMPACT);
  Handle ds(H5Dcreate2(parent.id, name.c_str(), file_type, space.id(), H5P_DEFAULT, plist.id(),
                       H5P_DEFAULT),
            Handle::Kind::Dataset);
  if (!ds.valid()) fail(parent.where(name), "cannot create dataset");
  if (total > 0 && H5Dwrite(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(parent.where(name), "cannot write dataset");
}

template <typename T>
std::vector<T> read_array(const Node& parent, const std::string& name, hid_t mem_type,
                          H5T_class_t expected_class, std::vector<hsize_t>* dims_out) {
  if (!exists(parent, name)) fail(parent.where(name), "missing dataset");
  Handle ds(H5Dopen2(parent.id, name.c_str(), H5P_DEFAULT), Handle::Kind::Dataset);
  if (!ds.valid()) fail(parent.where(name), "not a dataset");
  Handle type(H5Dget_type(ds.id()), Handle::Kind::Datatype);
  if (H5Tget_class(type.id()) != expected_class)
    fail(parent.where(name), expected_class == H5T_FLOAT ? "expected a floating-point dataset"
                                                         : "expected an integer dataset");
  // Stored at the schema's width, so that every loader reads (and hashes)
  // the stored values: a wider integer would be clipped here and wrapped by
  // another reader, a narrower float rounded.
  if (H5Tget_size(type.id()) != sizeof(T))
    fail(parent.where(name), std::string("stored as ") + std::to_string(8 * H5Tget_size(type.id())) + "-bit " +
                                 (expected_class == H5T_FLOAT ? "floats" : "integers") + ": the schema stores " +
                                 (expected_class == H5T_FLOAT ? "64-bit floats" : "32-bit integers"));
  Handle space(H5Dget_space(ds.id()), Handle::Kind::Dataspace);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0 || rank > 8) fail(parent.where(name), "unreadable dataspace (rank must be 0..8)");
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  // Bounded before allocating: a damaged or hostile file may claim any extent.
  hsize_t total = 1;
  for (hsize_t d : dims) {
    if (d != 0 && total > kMaxDatasetElements / d)
      fail(parent.where(name), "dataset larger than 1e8 elements (damaged or not a pullbounds file?)");
    total *= d;
  }
  std::vector<T> out(total);
  if (total > 0 && H5Dread(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(parent.where(name), "cannot read dataset (truncated or corrupt file?)");
  if (dims_out) *dims_out = dims;
  return out;
}

Handle open_attr(const Node& node, const std::string& name) {
  if (!has_attr(node, name)) fail(node.where("@" + name), "missing attribute");
  Handle a(H5Aopen(node.id, name.c_str(), H5P_DEFAULT), Handle::Kind::Attribute);
  if (!a.valid()) fail(node.where("@" + name), "cannot open attribute");
  return a;
}

void write_scalar_attr(const Node& node, const std::string& name, hid_t type, const void* value) {
  if (has_attr(node, name)) H5Adelete(node.id, name.c_str());
  Handle space(H5Screate(H5S_SCALAR), Handle::Kind::Dataspace);
  // A UTF-8 name (the schema's names are ASCII, so the same name) selects
  // HDF5 1.8's attribute message, which does not pad the name, datatype and
  // dataspace to 8 bytes each: 52 kB less on the MIT table's 10,000 attributes.
  Handle acpl(H5Pcreate(H5P_ATTRIBUTE_CREATE), Handle::Kind::Plist);
  H5Pset_char_encoding(acpl.id(), H5T_CSET_UTF8);
  Handle a(H5Acreate2(node.id, name.c_str(), type, space.id(), acpl.id(), H5P_DEFAULT),
           Handle::Kind::Attribute);
  if (!a.valid() || H5Awrite(a.id(), type, value) < 0)
    fail(node.where("@" + name), "cannot write attribute");
}

Handle string_type(size_t length) {
  Handle t(H5Tcopy(H5T_C_S1), Handle::Kind::Datatype);
  H5Tset_size(t.id(), std::max<size_t>(length, 1));
  H5Tset_strpad(t.id(), H5T_STR_NULLPAD);
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  return t;
}

std::string read_string_from(hid_t obj, bool is_attr, const std::string& where) {
  Handle type(is_attr ? H5Aget_type(obj) : H5Dget_type(obj), Handle::Kind::Datatype);
  if (H5Tget_class(type.id()) != H5T_STRING) fail(where, "expected a string");
  if (H5Tis_variable_str(type.id()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), Handle::Kind::Datatype);
    H5Tset_size(mem.id(), H5T_VARIABLE);
    H5Tset_cset(mem.id(), H5Tget_cset(type.id()));  // ASCII or UTF-8: the bytes as stored
    char* buf = nullptr;
    const herr_t rc = is_attr ? H5Aread(obj, mem.id(), &buf)
                              : H5Dread(obj, mem.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &buf);
    if (rc < 0) fail(where, "cannot read string");
    std::string s = buf ? buf : "";
    H5free_memory(buf);
    return s;
  }
  const size_t size = H5Tget_size(type.id());
  std::string s(size, '\0');
  Handle mem = string_type(size);
  H5Tset_cset(mem.id(), H5Tget_cset(type.id()));  // HDF5 converts between no two character sets
  const herr_t rc = is_attr ? H5Aread(obj, mem.id(), s.data())
                            : H5Dread(obj, mem.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
  if (rc < 0) fail(where, "cannot read string");
  s.resize(std::strlen(s.c_str()));
  return s;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    this->~Handle();
    id_ = o.id_;
    kind_ = o.kind_;
    o.id_ = -1;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ < 0) return;
  switch (kind_) {
    case Kind::File: H5Fclose(id_); break;
    case Kind::Group: H5Gclose(id_); break;
    case Kind::Dataset: H5Dclose(id_); break;
    case Kind::Dataspace: H5Sclose(id_); break;
    case Kind::Attribute: H5Aclose(id_); break;
    case Kind::Plist: H5Pclose(id_); break;
    case Kind::Datatype: H5Tclose(id_); break;
    case Kind::Object: H5Oclose(id_); break;
  }
  id_ = -1;
}

QuietErrors::QuietErrors() {
  const std::lock_guard<std::mutex> lock(quiet_mutex);
  if (quiet_depth++ == 0) {
    H5Eget_auto2(H5E_DEFAULT, &saved_func, &saved_data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
}

void QuietErrors::release() {
  if (!active_) return;
  active_ = false;
  const std::lock_guard<std::mutex> lock(quiet_mutex);
  if (--quiet_depth == 0) H5Eset_auto2(H5E_DEFAULT, saved_func, saved_data);
}

QuietErrors::~QuietErrors() { release(); }

QuietErrors& QuietErrors::operator=(QuietErrors&& other) noexcept {
  if (this != &other) {
    release();
    active_ = other.active_;
    other.active_ = false;
  }
  return *this;
}

std::string Node::where(const std::string& child) const {
  return file + ":" + path + "/" + child;
}

namespace {
// The file digest (h5io.h): a 512-byte HDF5 user block holding
// "pullbounds-file-sha256 <64 hex>\n" (zero padded) over every byte after it.
constexpr size_t kUserBlock = 512;
constexpr char kHdf5Signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
constexpr char kFileDigestTag[] = "pullbounds-file-sha256 ";
constexpr size_t kFileDigestTagSize = sizeof(kFileDigestTag) - 1;

bool has_signature_at(const std::vector<char>& bytes, size_t offset) {
  return bytes.size() >= offset + sizeof kHdf5Signature &&
         std::memcmp(bytes.data() + offset, kHdf5Signature, sizeof kHdf5Signature) == 0;
}

std::string body_digest(const std::vector<char>& bytes) {
  return io::sha256_hex(std::string(bytes.data() + kUserBlock, bytes.size() - kUserBlock));
}

// Writes the digest line into the user block of a whole file image.
void sign_image(std::vector<char>& image, const std::string& path) {
  if (!has_signature_at(image, kUserBlock)) fail(path, "cannot sign: no 512-byte user block before the HDF5 data");
  const std::string line = kFileDigestTag + body_digest(image) + "\n";
  std::fill(image.begin(), image.begin() + kUserBlock, '\0');
  std::copy(line.begin(), line.end(), image.begin());
}

// The first `limit` bytes of a file (all of it when it is shorter).
std::vector<char> read_file(const std::string& path, size_t limit = SIZE_MAX) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot read");
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, "cannot read");
  const size_t n = std::min(static_cast<size_t>(size), limit);
  std::vector<char> bytes(n);
  if (!in.seekg(0) || (n > 0 && !in.read(bytes.data(), static_cast<std::streamsize>(n)))) fail(path, "cannot read");
  return bytes;
}

// Refuses a file whose bytes do not match its digest, before HDF5 parses
// any of it. Files without a user block (the HDF5 signature at byte 0:
// tables and sweeps written before the digest, or not by pullbounds) and
// files that are not HDF5 at all go on to the checks that follow.
void check_file_digest(const std::string& path) {
  if (has_signature_at(read_file(path, sizeof kHdf5Signature), 0)) return;  // no need to read the rest
  const std::vector<char> bytes = read_file(path);
  const bool tagged = bytes.size() >= kFileDigestTagSize + 65 &&
                      std::memcmp(bytes.data(), kFileDigestTag, kFileDigestTagSize) == 0;
  if (!tagged) {
    if (has_signature_at(bytes, kUserBlock))
      fail(path, "damaged: its first 512 bytes do not hold the file digest (a changed or corrupted file)");
    return;  // not HDF5 (or not ours): H5Fis_hdf5 says so
  }
  if (bytes.size() <= kUserBlock) fail(path, "damaged: truncated inside its first 512 bytes");
  const std::string recorded(bytes.data() + kFileDigestTagSize, 64);
  if (bytes[kFileDigestTagSize + 64] != '\n' || recorded != body_digest(bytes))
    fail(path, "damaged: its bytes do not match the file digest in its first 512 bytes (a changed or corrupted file)");
}
}  // namespace

// Declared and documented in h5io.h.
void sign_file(const std::string& path) {
  if (has_signature_at(read_file(path, sizeof kHdf5Signature), 0)) return;  // written before the digest: left as it is
  std::vector<char> bytes = read_file(path);
  sign_image(bytes, path);
  write_image(path, bytes);
}

File File::create(const std::string& path) {
  File f;
  f.path_ = path;
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), Handle::Kind::Plist);
  compact_links(fcpl.id());
  H5Pset_obj_track_times(fcpl.id(), false);  // the root group too: identical content, identical bytes
  H5Pset_userblock(fcpl.id(), kUserBlock);    // for the file digest, written by close()
  // Chunk indexes with the smallest B-tree nodes (room for 2 chunks): a
  // dataset here is one chunk (up to 1 MiB), or one per column of a matrix,
  // and the default nodes (room for 64 chunks) were a fifth of the MIT table.
  H5Pset_istore_k(fcpl.id(), 1);
  // The earliest formats HDF5 can choose (readable by any HDF5 >= 1.8): the
  // version-0 superblock (version 1 with the istore_k above) has no
  // checksum, which the file image below needs (HDF5 1.10 rewrites an
  // image's superblock without recomputing a v2 one's checksum, and the file
  // would not open again).
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), Handle::Kind::Plist);
  H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_EARLIEST, H5F_LIBVER_V18);
  // Built in memory (the core driver, no backing store): HDF5 never writes
  // to the file system, so a full disk cannot leave the library in a failed
  // flush (which it did not survive: a crash on the next close), and close()
  // writes the finished image with checked system calls.
  H5Pset_fapl_core(fapl.id(), kImageIncrement, false);
  f.handle_ = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id()),
                     Handle::Kind::File);
  if (!f.handle_.valid()) fail(path, "cannot create HDF5 file");
  f.in_memory_ = true;
  return f;
}

File File::open_read(const std::string& path) {
  File f;
  f.path_ = path;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail(path, "no such file");
  if (std::filesystem::is_directory(status)) fail(path, "is a folder, not a file");
  check_file_digest(path);
  if (H5Fis_hdf5(path.c_str()) <= 0) fail(path, "not an HDF5 file (truncated or corrupt, or not a table)");
  f.handle_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), Handle::Kind::File);
  if (!f.handle_.valid()) fail(path, "cannot open HDF5 file (truncated or corrupt?)");
  return f;
}

File File::open_write(const std::string& path) {
  File f;
  f.path_ = path;
  f.handle_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), Handle::Kind::File);
  if (!f.handle_.valid()) fail(path, "cannot open HDF5 file for writing");
  return f;
}

namespace {
ValueClass class_of_type(hid_t type) {
  switch (H5Tget_class(type)) {
    case H5T_FLOAT: return ValueClass::Float;
    case H5T_INTEGER: return ValueClass::Integer;
    case H5T_STRING: return ValueClass::String;
    default: return ValueClass::Other;
  }
}
herr_t collect_attribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

ValueClass child_class(const Node& parent, const std::string& name) {
  const Handle object(H5Oopen(parent.id, name.c_str(), H5P_DEFAULT), Handle::Kind::Object);  // closed on every path
  if (object.id() < 0) fail(parent.where(name), "cannot open");
  const H5I_type_t kind = H5Iget_type(object.id());
  ValueClass c = ValueClass::Other;
  if (kind == H5I_GROUP) {
    c = ValueClass::Group;
  } else if (kind == H5I_DATASET) {
    Handle type(H5Dget_type(object.id()), Handle::Kind::Datatype);
    c = class_of_type(type.id());
  }
  return c;
}

ValueClass attribute_class(const Node& node, const std::string& name) {
  Handle a = open_attr(node, name);
  Handle type(H5Aget_type(a.id()), Handle::Kind::Datatype);
  return class_of_type(type.id());
}

std::vector<std::string> attribute_names(const Node& node) {
  std::vector<std::string> names;
  hsize_t index = 0;
  if (H5Aiterate2(node.id, H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute, &names) < 0)
    fail(node.file + ":" + node.path, "cannot list attributes");
  std::sort(names.begin(), names.end());
  return names;
}

void File::close() {
  if (!handle_.valid()) return;
  if (H5Fflush(handle_.id(), H5F_SCOPE_GLOBAL) < 0) fail(path_, "cannot flush");
  if (!in_memory_) {
    handle_ = Handle();
    // Edited in place (open_write): the digest covers the new bytes. A file
    // without a user block (written before the digest) stays without one.
    sign_file(path_);
    return;
  }
  const ssize_t size = H5Fget_file_image(handle_.id(), nullptr, 0);
  if (size < 0) fail(path_, "cannot take the file image");
  std::vector<char> image(static_cast<size_t>(size));
  if (H5Fget_file_image(handle_.id(), image.data(), image.size()) != size) fail(path_, "cannot take the file image");
  handle_ = Handle();
  // The core driver's image leaves out the user block (its superblock
  // already places the data 512 bytes in): put the block in front, then sign.
  std::vector<char> file(kUserBlock, '\0');
  file.insert(file.end(), image.begin(), image.end());
  sign_image(file, path_);
  write_image(path_, file);
}

void write_image(const std::string& path, const std::vector<char>& image) {
  // O_NOFOLLOW: a symbolic link planted at the path is refused, not followed.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, std::string("cannot open for writing: ") + std::strerror(errno));
  size_t done = 0;
  while (done < image.size()) {
    const ssize_t n = ::write(fd, image.data() + done, image.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : EIO;
      ::close(fd);
      fail(path, std::string("cannot write: ") + std::strerror(e));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int e = errno;
    ::close(fd);
    fail(path, std::string("cannot write (fsync): ") + std::strerror(e));
  }
  if (::close(fd) != 0) fail(path, std::string("cannot write (close): ") + std::strerror(errno));
}

namespace {
struct LinkCheck {
  std::vector<haddr_t> seen;
  std::string problem;
};
herr_t visit_link(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto* check = static_cast<LinkCheck*>(data);
  if (info->type != H5L_TYPE_HARD) {
    check->problem = std::string(name) + ": a " + (info->type == H5L_TYPE_SOFT ? "soft" : info->type == H5L_TYPE_EXTERNAL ? "external" : "user-defined") +
                     " link (a table holds plain hard links only)";
    return 1;
  }
  H5O_info_t oi;
  if (H5Oget_info_by_name2(group, name, &oi, H5O_INFO_BASIC, H5P_DEFAULT) < 0) {
    check->problem = std::string(name) + ": cannot inspect the object";
    return 1;
  }
  if (std::find(check->seen.begin(), check->seen.end(), oi.addr) != check->seen.end()) {
    check->problem = std::string(name) + ": a second name for an object reached before (duplicate hard link)";
    return 1;
  }
  check->seen.push_back(oi.addr);
  return 0;
}
}  // namespace

void check_plain_links(const Node& root) {
  LinkCheck check;
  if (H5Lvisit(root.id, H5_INDEX_NAME, H5_ITER_INC, visit_link, &check) < 0 && check.problem.empty())
    fail(root.file, "cannot walk the file's links");
  if (!check.problem.empty()) fail(root.file + ":/" + check.problem.substr(0, check.problem.find(':')),
                                   check.problem.substr(check.problem.find(':') + 2));
}

Handle create_group(const Node& parent, const std::string& name) {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), Handle::Kind::Plist);
  H5Pset_obj_track_times(gcpl.id(), false);
  compact_links(gcpl.id());
  Handle g(H5Gcreate2(parent.id, name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT),
           Handle::Kind::Group);
  if (!g.valid()) fail(parent.where(name), "cannot create group");
  return g;
}

Handle open_group(const Node& parent, const std::string& name) {
  if (!exists(parent, name)) fail(parent.where(name), "missing group");
  Handle g(H5Gopen2(parent.id, name.c_str(), H5P_DEFAULT), Handle::Kind::Group);
  if (!g.valid()) fail(parent.where(name), "not a group");
  return g;
}

bool exists(const Node& parent, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos) return false;
  return H5Lexists(parent.id, name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> children(const Node& parent) {
  std::vector<std::string> names;
  H5Literate(
      parent.id, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
      },
      &names);
  std::sort(names.begin(), names.end());
  return names;
}

void write_doubles(const Node& parent, const std::string& name, const std::vector<double>& data,
                   const std::vector<hsize_t>& dims) {
  write_array(parent, name, data, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void write_ints(const Node& parent, const std::string& name, const std::vector<int32_t>& data,
                const std::vector<hsize_t>& dims) {
  write_array(parent, name, data, dims, H5T_STD_I32LE, H5T_NATIVE_INT32);
}

void write_string_dataset(const Node& parent, const std::string& name, const std::string& text) {
  Handle type = string_type(text.size());
  Handle space(H5Screate(H5S_SCALAR), Handle::Kind::Dataspace);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), Handle::Kind::Plist);
  H5Pset_obj_track_times(plist.id(), false);
  Handle ds(H5Dcreate2(parent.id, name.c_str(), type.id(), space.id(), H5P_DEFAULT, plist.id(),
                       H5P_DEFAULT),
            Handle::Kind::Dataset);
  if (!ds.valid()) fail(parent.where(name), "cannot create dataset");
  std::string padded = text.empty() ? std::string(1, '\0') : text;
  if (H5Dwrite(ds.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()) < 0)
    fail(parent.where(name), "cannot write dataset");
}

std::vector<double> read_doubles(const Node& parent, const std::string& name,
                                 std::vector<hsize_t>* dims_out) {
  return read_array<double>(parent, name, H5T_NATIVE_DOUBLE, H5T_FLOAT, dims_out);
}

std::vector<int32_t> read_ints(const Node& parent, const std::string& name,
                               std::vector<hsize_t>* dims_out) {
  return read_array<int32_t>(parent, name, H5T_NATIVE_INT32, H5T_INTEGER, dims_out);
}

std::string read_string_dataset(const Node& parent, const std::string& name) {
  if (!exists(parent, name)) fail(parent.where(name), "missing dataset");
  Handle ds(H5Dopen2(parent.id, name.c_str(), H5P_DEFAULT), Handle::Kind::Dataset);
  if (!ds.valid()) fail(parent.where(name), "not a dataset");
  return read_string_from(ds.id(), false, parent.where(name));
}

void write_attr(const Node& node, const std::string& name, const std::string& value) {
  Handle type = string_type(value.size());
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  write_scalar_attr(node, name, type.id(), padded.data());
}

void write_attr(const Node& node, const std::string& name, int64_t value) {
  write_scalar_attr(node, name, H5T_NATIVE_INT64, &value);
}

void write_attr(const Node& node, const std::string& name, double value) {
  write_scalar_attr(node, name, H5T_NATIVE_DOUBLE, &value);
}

bool has_attr(const Node& node, const std::string& name) {
  return H5Aexists(node.id, name.c_str()) > 0;
}

std::string read_attr_string(const Node& node, const std::string& name) {
  Handle a = open_attr(node, name);
  return read_string_from(a.id(), true, node.where("@" + name));
}

int64_t read_attr_int(const Node& node, const std::string& name) {
  Handle a = open_attr(node, name);
  Handle type(H5Aget_type(a.id()), Handle::Kind::Datatype);
  if (H5Tget_class(type.id()) != H5T_INTEGER) fail(node.where("@" + name), "expected an integer");
  int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) fail(node.where("@" + name), "cannot read");
  return v;
}

double read_attr_double(const Node& node, const std::string& name) {
  Handle a = open_attr(node, name);
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) fail(node.where("@" + name), "cannot read");
  return v;
}

}  // namespace pullbounds::h5
