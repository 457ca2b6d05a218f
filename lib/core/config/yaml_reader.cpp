#include "config/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace pullbounds::config {

std::string read_yaml_text(const std::string& path, size_t max_bytes, const std::string& noun) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ":0: (file) = " + path + ": cannot open " + noun + " file");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw ConfigError(path + ":0: (file) = " + path + ": larger than " + std::to_string(max_bytes >> 20) +
                        " MiB: not a " + noun);
  }
  if (text.find('\0') != std::string::npos)
    throw ConfigError(path + ":0: (file) = " + path + ": holds a NUL byte: not a text " + noun);
  return text;
}

YAML::Node parse_one_document(const std::string& text, const std::string& path, const std::string& noun) {
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.size() > 1)
      throw ConfigError(path + ":" + std::to_string(YamlReader::line(docs[1])) + ": (yaml) = second document: a " +
                        noun + " is one YAML document (a second one would be ignored)");
    return docs.empty() ? YAML::Node() : docs[0];
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": (yaml) = ?: " + e.msg);
  }
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1] ? 1 : 0)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

int YamlReader::line(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const int l = node.Mark().line;
  return l >= 0 ? l + 1 : 0;
}

namespace {
constexpr size_t kShownChars = 120;  // of a scalar in a message
}  // namespace

std::string YamlReader::show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(missing)";
  if (node.IsScalar()) {
    // Control characters (a NUL would end the message as a C string) as
    // \xNN, and long values cut: the message stays one readable line.
    std::string out;
    for (unsigned char ch : node.Scalar()) {
      if (out.size() >= kShownChars) {
        out += "...";
        break;
      }
      if (ch < 0x20 || ch == 0x7f) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", ch);
        out += buf;
      } else {
        out += static_cast<char>(ch);
      }
    }
    return out;
  }
  if (node.IsSequence()) return "[...]";
  return "{...}";
}

void YamlReader::fail(const YAML::Node& node, const std::string& key_path,
                      const std::string& rule) const {
  std::ostringstream os;
  os << file_ << ":" << line(node) << ": " << key_path << " = " << show(node) << ": " << rule;
  throw ConfigError(os.str());
}

void YamlReader::require_map(const YAML::Node& node, const std::string& key_path) const {
  if (!node.IsMap()) fail(node, key_path, "must be a mapping");
}

void YamlReader::require_sequence(const YAML::Node& node, const std::string& key_path) const {
  if (!node.IsSequence()) fail(node, key_path, "must be a list");
}

void YamlReader::check_keys(const YAML::Node& map, const std::string& key_path,
                            std::initializer_list<const char*> allowed) const {
  require_map(map, key_path);
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      // yaml-cpp keeps both entries and lookups find the first: the second
      // would be silently ignored.
      const std::string path = key_path.empty() ? key : key_path + "." + key;
      std::ostringstream os;
      os << file_ << ":" << line(kv.first) << ": " << path << " = " << show(kv.second)
         << ": key given twice in one map";
      throw ConfigError(os.str());
    }
    if (std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) continue;
    std::string best;
    size_t best_d = 1000;
    for (const char* a : allowed) {
      const size_t d = edit_distance(key, a);
      if (d < best_d) {
        best_d = d;
        best = a;
      }
    }
    const std::string path = key_path.empty() ? key : key_path + "." + key;
    std::string rule = "unknown key";
    if (!best.empty()) rule += " (did you mean '" + best + "'?)";
    std::ostringstream os;
    os << file_ << ":" << line(kv.first) << ": " << path << " = " << show(kv.second) << ": " << rule;
    throw ConfigError(os.str());
  }
}

double YamlReader::number(const YAML::Node& node, const std::string& key_path) const {
  if (!node.IsDefined() || node.IsNull()) fail(node, key_path, "required number is missing");
  if (!node.IsScalar()) fail(node, key_path, "must be a number");
  const std::string& s = node.Scalar();
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
    fail(node, key_path, "must be a finite number");
  double v = 0;
  try {
    size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    fail(node, key_path, "must be a number");
  }
  if (!std::isfinite(v)) fail(node, key_path, "must be a finite number");
  return v;
}

double YamlReader::positive(const YAML::Node& node, const std::string& key_path) const {
  const double v = number(node, key_path);
  if (!(v > 0)) fail(node, key_path, "must be > 0");
  return v;
}

long YamlReader::integer(const YAML::Node& node, const std::string& key_path, long min, long max) const {
  const double v = number(node, key_path);
  if (v != std::floor(v)) fail(node, key_path, "must be a whole number");
  if (v < static_cast<double>(min) || v > static_cast<double>(max))
    fail(node, key_path, "must lie in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<long>(v);
}

std::string YamlReader::string(const YAML::Node& node, const std::string& key_path) const {
  if (!node.IsDefined() || node.IsNull()) fail(node, key_path, "required value is missing");
  if (!node.IsScalar()) fail(node, key_path, "must be a string");
  return node.Scalar();
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& key_path) const {
  const std::string v = string(node, key_path);
  if (v == "true") return true;
  if (v == "false") return false;
  fail(node, key_path, "must be true or false");
}

Vec2 YamlReader::point(const YAML::Node& node, const std::string& key_path) const {
  if (!node.IsSequence() || node.size() != 2) fail(node, key_path, "must be a point [x, y] in metres");
  return {number(node[0], key_path + "[0]"), number(node[1], key_path + "[1]")};
}

std::vector<Vec2> YamlReader::points(const YAML::Node& node, const std::string& key_path) const {
  require_sequence(node, key_path);
  std::vector<Vec2> out;
  for (size_t i = 0; i < node.size(); ++i)
    out.push_back(point(node[i], key_path + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace pullbounds::config
