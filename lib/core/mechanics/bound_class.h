#pragma once
// The pressure-distribution classes whose angular-velocity bounds we compute
// (docs/theory.md §3). Spelled in configs and on the command line as
// "exact", "fraction:F" and "peshkin"; in tables and CSV columns as
// "exact", "fraction_F" and "peshkin" (F printed shortest-round-trip).

#include <cstddef>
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

// The one class rule on a support of `points` points (docs/theory.md §3):
// fraction f needs 0 < f <= 1 and f N >= 1 (a point can carry at most
// 1 / (f N) of the mass, and the masses sum to 1). Empty when it holds, else
// the rule broken as one sentence naming f and N. Every entry point applies
// it (configs, the CLI, the online API, Python) through make_support_set.
std::string class_rule_violation(const BoundClass& bound_class, size_t points);
std::string format_number(double value);  // shortest round-trip decimal

}  // namespace pullbounds::mechanics
