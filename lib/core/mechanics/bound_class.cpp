#include "mechanics/bound_class.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pullbounds::mechanics {

std::string format_number(double value) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

std::string BoundClass::to_string() const {
  switch (kind) {
    case ClassKind::Exact: return "exact";
    case ClassKind::Peshkin: return "peshkin";
    case ClassKind::Fraction: return "fraction:" + format_number(fraction);
  }
  return "?";
}

std::string BoundClass::key() const {
  switch (kind) {
    case ClassKind::Exact: return "exact";
    case ClassKind::Peshkin: return "peshkin";
    case ClassKind::Fraction: return "fraction_" + format_number(fraction);
  }
  return "?";
}

std::string class_rule_violation(const BoundClass& bound_class, size_t points) {
  if (bound_class.kind != ClassKind::Fraction) return {};
  const double f = bound_class.fraction, n = static_cast<double>(points);
  if (!(f > 0.0 && f <= 1.0)) return "fraction " + format_number(f) + " must lie in (0, 1]";
  if (!(f * n >= 1.0))
    return "fraction " + format_number(f) + " x " + std::to_string(points) +
           " support points < 1: no distribution of the class exists (f N >= 1 is needed)";
  return {};
}

BoundClass parse_bound_class(const std::string& text) {
  if (text == "exact") return {ClassKind::Exact, 1.0};
  if (text == "peshkin") return {ClassKind::Peshkin, 1.0};
  for (const std::string prefix : {"fraction:", "fraction_"}) {
    if (text.rfind(prefix, 0) != 0) continue;
    const std::string number = text.substr(prefix.size());
    double f = NAN;
    auto res = std::from_chars(number.data(), number.data() + number.size(), f);
    if (res.ec != std::errc() || res.ptr != number.data() + number.size() || !std::isfinite(f))
      throw std::invalid_argument("'" + text + "': fraction must be a number, e.g. fraction:0.5");
    if (!(f > 0.0 && f <= 1.0))
      throw std::invalid_argument("'" + text + "': fraction must lie in (0, 1]");
    return {ClassKind::Fraction, f};
  }
  throw std::invalid_argument("'" + text + "': class must be exact, fraction:F or peshkin");
}

}  // namespace pullbounds::mechanics
