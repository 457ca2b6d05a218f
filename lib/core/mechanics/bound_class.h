#pragma once
// The pressure-distribution classes whose angular-velocity bounds we compute
// (SPEC section 3). Spelled in configs and on the command line as
// "exact", "fraction:F" and "peshkin"; in tables and CSV columns as
// "exact", "fraction_F" and "peshkin" (F printed shortest-round-trip).

#include <string>

namespace pullbounds::mechanics {

enum class ClassKind { Exact, Fraction, Peshkin };

struct BoundClass {
  ClassKind kind = ClassKind::Exact;
  double fraction = 1.0;  // only for Fraction: at least this share of R is in contact

  std::string to_string() const;  // "fraction:0.5"
  std::string key() const;        // "fraction_0.5"
  bool operator==(const BoundClass& o) const {
    return kind == o.kind && (kind != ClassKind::Fraction || fraction == o.fraction);
  }
};

// Parses either spelling; throws std::invalid_argument with the rule broken.
BoundClass parse_bound_class(const std::string& text);
std::string format_number(double value);  // shortest round-trip decimal

}  // namespace pullbounds::mechanics
