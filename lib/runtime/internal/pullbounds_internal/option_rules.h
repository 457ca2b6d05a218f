#pragma once
// How every Options::validate() states a broken rule (Ceres-style IsValid):
// "Type::field = value: rule", one string per rule, all of them at once.
// Internal (not installed): the public headers only promise the format.

#include <cstdio>
#include <string>
#include <vector>

namespace pullbounds::options {

class Rules {
 public:
  explicit Rules(std::string type) : prefix_(std::move(type) + "::") {}
  // Records `rule` for `field` when `ok` is false.
  void check(bool ok, const std::string& field, const std::string& value, const std::string& rule) {
    if (!ok) out_.push_back(prefix_ + field + " = " + value + ": " + rule);
  }
  void check(bool ok, const std::string& field, double value, const std::string& rule) {
    check(ok, field, number(value), rule);
  }
  void check(bool ok, const std::string& field, int value, const std::string& rule) {
    check(ok, field, std::to_string(value), rule);
  }
  // A nested Options' rules, renamed "Nested::x" -> "Type::member.x".
  void nest(const std::string& member, const std::vector<std::string>& broken) {
    for (const std::string& b : broken) {
      const size_t colons = b.find("::");
      out_.push_back(prefix_ + member + "." + (colons == std::string::npos ? b : b.substr(colons + 2)));
    }
  }
  std::vector<std::string> take() { return std::move(out_); }

  static std::string number(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
  }

 private:
  std::string prefix_;
  std::vector<std::string> out_;
};

// "a; b; c" for an exception message.
inline std::string joined(const std::vector<std::string>& broken) {
  std::string all;
  for (const std::string& b : broken) all += (all.empty() ? "" : "; ") + b;
  return all;
}

}  // namespace pullbounds::options
