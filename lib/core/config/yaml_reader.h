#pragma once
// Checked access to yaml-cpp nodes: every failure becomes a ConfigError of the
// form "FILE:LINE: key.path = value: rule". Unknown map keys are rejected with
// the nearest allowed key suggested. Internal to the config module.

#include "config/config.h"

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

namespace pullbounds::config {

// The text of a YAML file, bounded before it is held in memory: ConfigError
// "PATH:0: (file) = PATH: rule" when it cannot be opened, is larger than
// max_bytes or holds a NUL byte. `noun` ("config", "scene") names the kind
// of file in the rules.
std::string read_yaml_text(const std::string& path, size_t max_bytes, const std::string& noun);

// The one YAML document of `text` (a null node when there is none):
// ConfigError "PATH:LINE: (yaml) = ...: rule" for a syntax error or a second
// document (which yaml-cpp's Load would silently ignore).
YAML::Node parse_one_document(const std::string& text, const std::string& path, const std::string& noun);

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key_path,
                         const std::string& rule) const;
  void check_keys(const YAML::Node& map, const std::string& key_path,
                  std::initializer_list<const char*> allowed) const;
  void require_map(const YAML::Node& node, const std::string& key_path) const;
  void require_sequence(const YAML::Node& node, const std::string& key_path) const;

  double number(const YAML::Node& node, const std::string& key_path) const;  // finite
  double positive(const YAML::Node& node, const std::string& key_path) const;
  long integer(const YAML::Node& node, const std::string& key_path, long min, long max) const;
  std::string string(const YAML::Node& node, const std::string& key_path) const;
  bool boolean(const YAML::Node& node, const std::string& key_path) const;  // true or false, nothing else
  Vec2 point(const YAML::Node& node, const std::string& key_path) const;
  std::vector<Vec2> points(const YAML::Node& node, const std::string& key_path) const;

  static int line(const YAML::Node& node);  // 1-based, 0 when unknown
  static std::string show(const YAML::Node& node);

 private:
  std::string file_;
};

// Levenshtein distance, for "did you mean" suggestions.
size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace pullbounds::config
