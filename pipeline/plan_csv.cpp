#include "plan_csv.h"

#include "cli.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace pullbounds::cli {
namespace {

double number(const std::string& text, const std::string& where, const char* column) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw std::runtime_error(where + ": " + column + " '" + text + "' is not a finite number");
  return v;
}

}  // namespace

PlanCsv read_plan_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the plan file");
  PlanCsv plan;
  std::string line;
  size_t n = 0;
  double length = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = path + ":" + std::to_string(n);
    if (line.size() > PathLimits::kMaxLineLength) throw std::runtime_error(where + ": line longer than 4096 characters");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) {
      if (line != kPlanCsvHeader)
        throw std::runtime_error(where + ": expected the header '" + std::string(kPlanCsvHeader) +
                                 "' (a plan written by pullbounds-plan -o)");
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> f;
    try {
      f = split_csv_line(line);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
    if (f.size() != 12) throw std::runtime_error(where + ": expected 12 columns, found " + std::to_string(f.size()));
    const size_t row = plan.lower.size();
    if (f[0] != std::to_string(row)) throw std::runtime_error(where + ": i = '" + f[0] + "', expected " + std::to_string(row));
    if (row > PathLimits::kMaxSegments) throw std::runtime_error(where + ": more than 1000000 steps");
    const double d = number(f[1], where, "d"), phi = number(f[2], where, "phi");
    const double x = number(f[3], where, "x"), y = number(f[4], where, "y");
    const double lo = number(f[7], where, "lower"), hi = number(f[8], where, "upper");
    if (!(lo <= hi)) throw std::runtime_error(where + ": lower > upper");
    const long k = static_cast<long>(number(f[10], where, "contact"));
    if (f[10] != std::to_string(k) || k < 0) throw std::runtime_error(where + ": contact '" + f[10] + "' is not an index");
    if (row == 0) {
      if (d != 0) throw std::runtime_error(where + ": the start row has d = " + f[1] + ", expected 0");
      if (!(std::abs(x) <= 1e4 && std::abs(y) <= 1e4)) throw std::runtime_error(where + ": start x, y beyond 1e4 m");
      plan.object = f[9];
      plan.contact = k;
      plan.class_key = f[11];
      plan.x0 = x;
      plan.y0 = y;
      plan.lower0 = lo;
      plan.upper0 = hi;
    } else {
      if (f[9] != plan.object || k != plan.contact || f[11] != plan.class_key)
        throw std::runtime_error(where + ": object, contact and class differ from the start row's");
      const PathRuleViolation v = check_segment(d, phi, length);
      if (!v.ok()) throw std::runtime_error(where + ": " + v.field + ": " + v.rule);
      length += d;
      plan.path.push_back({d, phi});
    }
    plan.lower.push_back(lo);
    plan.upper.push_back(hi);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (plan.path.empty()) throw std::runtime_error(path + ": no steps (a plan has a start row and at least one step)");
  return plan;
}

}  // namespace pullbounds::cli
