#pragma once
// Minimal command-line handling shared by the stage binaries: --flag VALUE,
// --flag=VALUE, boolean --flag, positionals; unknown flags are an error.
// --help prints the usage and --version the version and commit (exit 0).
// Usage errors print one line and exit 2; run() maps exceptions from the
// library to one line and exit 1.

#include <functional>
#include <stdexcept>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace pullbounds::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  // `valued` flags take a value; `switches` do not. Names include the dashes.
  Args(int argc, char** argv, std::set<std::string> valued, std::set<std::string> switches);
  std::optional<std::string> get(const std::string& flag) const;
  std::string require(const std::string& flag) const;
  // --threads T in 1..kMaxThreads, or `fallback` when absent.
  static constexpr long kMaxThreads = 1024;
  int threads(int fallback) const;
  // The output path, given as -o PATH or --output PATH (required).
  std::string output() const;
  bool has(const std::string& flag) const { return switches_.count(flag) > 0; }
  const std::vector<std::string>& positionals() const { return positionals_; }
  // A finite number in [lo, hi] (checked before any use); `unit` names the
  // unit in the message. Absent: `fallback`, or a usage error when none.
  double number(const std::string& flag, double lo, double hi, const std::string& unit,
                std::optional<double> fallback = std::nullopt) const;
  // A whole number in [lo, hi], range-checked as a double before the cast.
  long integer(const std::string& flag, long lo, long hi, std::optional<long> fallback = std::nullopt) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> switches_;
  std::vector<std::string> positionals_;
};

double parse_number(const std::string& text, const std::string& what);
std::vector<double> parse_numbers(const std::string& text, size_t count, const std::string& what);
// The same with every number in [lo, hi] (`unit` for the message).
double parse_number(const std::string& text, const std::string& what, double lo, double hi, const std::string& unit);
std::vector<double> parse_numbers(const std::string& text, size_t count, const std::string& what, double lo,
                                  double hi, const std::string& unit);
// "[lo, hi] unit", the form every range message and --help uses.
std::string range_text(double lo, double hi, const std::string& unit);

// JSON output of the stage binaries (one line each, a stable interface):
// a number with `significant` digits (17 round-trips a double), null when
// not finite; a string quoted and escaped (quotes, backslashes, control
// characters), so that names and messages can never break the line.
std::string json_number(double value, int significant = 17);
std::string json_string(const std::string& text);

// CSV fields (RFC 4180, one line): csv_field quotes a field holding a comma,
// a quote or a line break (quotes doubled); split_csv_line undoes it and
// throws std::invalid_argument on an unterminated quote.
std::string csv_field(const std::string& text);
std::vector<std::string> split_csv_line(const std::string& line);

// Advice lines (config::advisories and the like) on stderr as
// "PROGRAM: warning: LINE", at most kMaxAdvisoryLines of them and a count of the rest.
inline constexpr size_t kMaxAdvisoryLines = 10;
void print_advisories(const char* program, const std::vector<std::string>& lines);

// Runs body(); prints "PROGRAM: error: MESSAGE" and returns 2 for usage
// errors, 1 for any other exception; `usage` is printed for --help and usage errors.
int run(const char* program, const std::string& usage, int argc, char** argv,
        const std::function<int()>& body);

}  // namespace pullbounds::cli
