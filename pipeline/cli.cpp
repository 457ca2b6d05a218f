#include "cli.h"

#include "io/json_text.h"
#include "pullbounds/build_info.h"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

namespace pullbounds::cli {

Args::Args(int argc, char** argv, std::set<std::string> valued, std::set<std::string> switches) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a, value;
      bool inline_value = false;
      if (const auto eq = a.find('='); eq != std::string::npos) {
        name = a.substr(0, eq);
        value = a.substr(eq + 1);
        inline_value = true;
      }
      if (valued.count(name)) {
        if (!inline_value) {
          if (i + 1 >= argc) throw UsageError(name + " needs a value");
          value = argv[++i];
        }
        values_[name] = value;
      } else if (switches.count(name) && !inline_value) {
        switches_.insert(name);
      } else {
        throw UsageError("unknown option " + name);
      }
    } else if (a == "-o") {
      if (!valued.count("-o")) throw UsageError("unknown option -o");
      if (i + 1 >= argc) throw UsageError("-o needs a value");
      values_["-o"] = argv[++i];
    } else {
      positionals_.push_back(a);
    }
  }
}

std::optional<std::string> Args::get(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::require(const std::string& flag) const {
  auto v = get(flag);
  if (!v) throw UsageError("missing required option " + flag);
  return *v;
}

int Args::threads(int fallback) const {
  const long clamped = std::max(1L, std::min(static_cast<long>(fallback), kMaxThreads));
  return static_cast<int>(integer("--threads", 1, kMaxThreads, clamped));
}

std::string Args::output() const {
  if (auto o = get("-o")) return *o;
  return require("--output");
}

double parse_number(const std::string& text, const std::string& what) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    throw UsageError(what + " = '" + text + "': must be a finite number");
  }
}

std::vector<double> parse_numbers(const std::string& text, size_t count, const std::string& what) {
  if (text.size() > 64 * count + 64) throw UsageError(what + ": value too long");
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',') && out.size() <= count) out.push_back(parse_number(item, what));
  if (out.size() != count)
    throw UsageError(what + " = '" + text + "': expected " + std::to_string(count) + " comma-separated numbers");
  return out;
}

std::string range_text(double lo, double hi, const std::string& unit) {
  std::ostringstream o;
  o << "[" << lo << ", " << hi << "]" << (unit.empty() ? "" : " " + unit);
  return o.str();
}

double parse_number(const std::string& text, const std::string& what, double lo, double hi,
                    const std::string& unit) {
  const double v = parse_number(text, what);
  if (!(v >= lo && v <= hi)) throw UsageError(what + " = '" + text + "': must be in " + range_text(lo, hi, unit));
  return v;
}

std::vector<double> parse_numbers(const std::string& text, size_t count, const std::string& what, double lo,
                                  double hi, const std::string& unit) {
  std::vector<double> out = parse_numbers(text, count, what);
  for (double v : out)
    if (!(v >= lo && v <= hi))
      throw UsageError(what + " = '" + text + "': every number must be in " + range_text(lo, hi, unit));
  return out;
}

double Args::number(const std::string& flag, double lo, double hi, const std::string& unit,
                    std::optional<double> fallback) const {
  auto v = get(flag);
  if (!v) {
    if (fallback) return *fallback;
    throw UsageError("missing required option " + flag);
  }
  return parse_number(*v, flag, lo, hi, unit);
}

long Args::integer(const std::string& flag, long lo, long hi, std::optional<long> fallback) const {
  auto text = get(flag);
  if (!text) {
    if (fallback) return *fallback;
    throw UsageError("missing required option " + flag);
  }
  const double v = parse_number(*text, flag);
  if (v != std::floor(v)) throw UsageError(flag + " = '" + *text + "': must be a whole number");
  // Compared as doubles, so a value beyond the range of long is refused before the cast.
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)))
    throw UsageError(flag + " = '" + *text + "': must be in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<long>(v);
}

std::string json_number(double value, int significant) { return io::json_number(value, significant); }

std::string json_string(const std::string& text) { return io::json_string(text); }

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"' && fields.back().empty()) {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  if (quoted) throw std::invalid_argument("unterminated quoted field");
  return fields;
}

int run(const char* program, const std::string& usage, int argc, char** argv,
        const std::function<int()>& body) {
  // A stage binary owns its process: HDF5 prints nothing, ever, so every
  // error is our one line. (The runtime library itself silences HDF5 only
  // while its files are open, for host processes; HDF5 can still report at
  // exit that it could not close a damaged file, which here would be a
  // second line after the one-line error.)
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // Standard output is an output like any other: a failed write there (a full
  // device, a closed descriptor) is an error, reported once, exit 1.
  auto stdout_ok = [&]() {
    std::cout.flush();
    const bool ok = std::cout.good() && std::fflush(stdout) == 0 && !std::ferror(stdout);
    if (!ok) std::cerr << program << ": error: cannot write to standard output (closed or full)\n";
    return ok;
  };
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::cout << usage << "\n  --version prints the version and the git commit it was built from.\n";
      return stdout_ok() ? 0 : 1;
    }
    if (std::strcmp(argv[i], "--version") == 0 || std::strcmp(argv[i], "-V") == 0) {
      std::cout << program << " " << pullbounds::version_string() << " (commit " << pullbounds::git_commit() << ")\n";
      return stdout_ok() ? 0 : 1;
    }
  }
  try {
    const int code = body();
    if (!stdout_ok()) return 1;
    return code;
  } catch (const UsageError& e) {
    // One line, then where the whole usage is: the error is what the user needs to see.
    std::cerr << program << ": error: " << e.what() << "\n" << program << ": see " << program << " --help\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

void print_advisories(const char* program, const std::vector<std::string>& lines) {
  for (size_t i = 0; i < lines.size() && i < kMaxAdvisoryLines; ++i)
    std::fprintf(stderr, "%s: warning: %s\n", program, lines[i].c_str());
  if (lines.size() > kMaxAdvisoryLines)
    std::fprintf(stderr, "%s: warning: ... and %zu more like it\n", program, lines.size() - kMaxAdvisoryLines);
}

}  // namespace pullbounds::cli
