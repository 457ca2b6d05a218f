#include "pullbounds_internal/table_digest.h"

#include "pullbounds/table_schema.h"
#include "pullbounds_internal/sha256.h"

#include <cstring>
#include <stdexcept>

namespace pullbounds::h5 {
namespace {

static_assert(sizeof(double) == 8 && sizeof(int64_t) == 8 && sizeof(int32_t) == 4, "digest widths");

bool little_endian() {
  const uint32_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

template <typename T>
void append_le(std::string& out, const T* data, size_t n) {
  // The hosts this builds on are little-endian; a big-endian one is refused rather than mis-hashed.
  if (!little_endian()) throw std::runtime_error("content digest: big-endian hosts are not supported");
  out.append(reinterpret_cast<const char*>(data), n * sizeof(T));
}

std::string dims_text(const std::vector<hsize_t>& dims) {
  std::string s;
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? "," : "") + std::to_string(dims[i]);
  return s;
}

void walk(const Node& node, bool root, std::string& out) {
  for (const std::string& name : attribute_names(node)) {
    if (root && name == schema::kAttrDigest) continue;
    const std::string head = "A " + node.path + "@" + name;
    switch (attribute_class(node, name)) {
      case ValueClass::Float: {
        const double v = read_attr_double(node, name);
        out += head + " f8\n";
        append_le(out, &v, 1);
        break;
      }
      case ValueClass::Integer: {
        const int64_t v = read_attr_int(node, name);
        out += head + " i8\n";
        append_le(out, &v, 1);
        break;
      }
      case ValueClass::String: {
        const std::string v = read_attr_string(node, name);
        out += head + " s " + std::to_string(v.size()) + "\n" + v;
        break;
      }
      default:
        throw std::runtime_error(node.where("@" + name) + ": attribute of a type the schema does not use");
    }
  }
  for (const std::string& name : children(node)) {
    const std::string path = node.path + "/" + name;
    switch (child_class(node, name)) {
      case ValueClass::Group: {
        Handle g = open_group(node, name);
        walk(Node{g.id(), node.file, path}, false, out);
        break;
      }
      case ValueClass::Float: {
        std::vector<hsize_t> dims;
        const std::vector<double> v = read_doubles(node, name, &dims);
        out += "D " + path + " f8 " + dims_text(dims) + "\n";
        append_le(out, v.data(), v.size());
        break;
      }
      case ValueClass::Integer: {
        std::vector<hsize_t> dims;
        const std::vector<int32_t> v = read_ints(node, name, &dims);
        out += "D " + path + " i4 " + dims_text(dims) + "\n";
        append_le(out, v.data(), v.size());
        break;
      }
      case ValueClass::String: {
        const std::string v = read_string_dataset(node, name);
        out += "D " + path + " s " + std::to_string(v.size()) + "\n" + v;
        break;
      }
      default:
        throw std::runtime_error(node.where(name) + ": an object of a kind the schema does not use");
    }
  }
}

}  // namespace

std::string content_digest(const Node& root) {
  std::string serial;
  walk(root, true, serial);
  return io::sha256_hex(serial);
}

void write_content_digest(const std::string& path) {
  std::string digest;
  {
    const File f = File::open_read(path);
    digest = content_digest(f.root());
  }
  File f = File::open_write(path);
  write_attr(f.root(), schema::kAttrDigest, digest);
  f.close();
}

}  // namespace pullbounds::h5
