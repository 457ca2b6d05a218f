#include "pullbounds/path.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace pullbounds {

std::vector<Segment> segments_from_polyline(const std::vector<ContactPoint>& v) {
  std::vector<Segment> out;
  double heading = 0.0;
  for (size_t i = 1; i < v.size(); ++i) {
    const double dx = v[i].x - v[i - 1].x, dy = v[i].y - v[i - 1].y;
    const double d = std::hypot(dx, dy);
    if (d > 0.0) heading = std::atan2(dy, dx);
    out.push_back({d, heading});
  }
  return out;
}

namespace {

bool parse_double(const std::string& text, double& value) {
  const char* begin = text.c_str();
  while (*begin == ' ' || *begin == '\t') ++begin;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE) return false;
  while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
  return *end == '\0';
}

}  // namespace

PathRuleViolation check_segment(double d, double phi, double length_before) {
  if (!std::isfinite(d) || !std::isfinite(phi)) return {"path", "d and phi must be finite"};
  if (d < 0.0) return {"d", "segment lengths must be >= 0 (metres)"};
  if (d > PathLimits::kMaxSegmentLength) return {"d", "a segment must be at most 100 m (split longer pulls)"};
  if (std::abs(phi) > PathLimits::kMaxAbsHeading) return {"phi", "a heading must be in [-1000, 1000] rad"};
  if (length_before + d > PathLimits::kMaxTotalLength) return {"path", "the path is longer than 10000 m in total"};
  return {};
}

std::vector<Segment> read_path_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the path file");
  std::vector<Segment> out;
  std::string line;
  double total = 0.0;
  for (long number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (line.size() > PathLimits::kMaxLineLength)
      throw std::runtime_error(where + "line longer than " + std::to_string(PathLimits::kMaxLineLength) +
                               " characters");
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw std::runtime_error(where + "expected two columns 'd,phi' (metres, radians)");
    double d = 0, phi = 0;
    const std::string a = line.substr(0, comma), b = line.substr(comma + 1);
    if (!parse_double(a, d) || !parse_double(b, phi)) {
      if (out.empty() && a.find('d') != std::string::npos && b.find("phi") != std::string::npos) continue;  // header
      throw std::runtime_error(where + "'" + line + "' is not two numbers 'd,phi'");
    }
    if (const PathRuleViolation v = check_segment(d, phi, total); !v.ok())
      throw std::runtime_error(where + (v.field == "d" ? "d = " + a + ": " : v.field == "phi" ? "phi = " + b + ": " : "") +
                               v.rule);
    total += d;
    if (out.size() >= PathLimits::kMaxSegments)
      throw std::runtime_error(where + "more than 1000000 segments");
    out.push_back({d, phi});
  }
  if (out.empty()) throw std::runtime_error(path + ": no segments (expected lines 'd,phi')");
  return out;
}

}  // namespace pullbounds
