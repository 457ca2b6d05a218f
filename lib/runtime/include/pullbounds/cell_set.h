#pragma once
/// \file
/// Certified cells as one value (docs/theory.md §9-§10): what the sweep
/// computes, the fitter dominates, a table stores, the runtime reads and the
/// online API returns. Cell c is the interval [rho[c], rho[c+1]] with
///
///   omega_hi(rho) <= upper[2c] + upper[2c+1] sin(rho)
///   omega_lo(rho) >= lower[2c] + lower[2c+1] sin(rho)     (rad/m)
///
/// for every rho of the cell, when status[c] is Ok; no claim is made on a
/// cell of another status. The two statuses and the kinds are stored as the
/// enums' integer values (tables/SCHEMA.md): one codec reads and writes them
/// (pullbounds_internal/cell_set_io.h) and refuses any other value.

#include "pullbounds/bound_side.h"
#include "pullbounds/visibility.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

/// The outcome of a bound at one rho (a sample) or on one cell.
enum class BoundStatus : int32_t {
  Ok = 0,               ///< the bounds hold
  InfeasibleClass = 1,  ///< no distribution of the class has this CoP (docs/theory.md §3)
  Failed = 2,           ///< a numerical failure: no claim (never silent)
};
/// "ok", "infeasible_class", "failed".
inline const char* to_string(BoundStatus status) {
  switch (status) {
    case BoundStatus::Ok: return "ok";
    case BoundStatus::InfeasibleClass: return "infeasible_class";
    case BoundStatus::Failed: return "failed";
  }
  return "?";
}

/// How a cell's certificate was found (docs/theory.md §9): a constant over the
/// cell, a multiple of sin(rho) (cells ending at rho = 0 or +-pi), or a line
/// in sin(rho).
enum class CellKind : int32_t { Constant = 0, Sine = 1, Affine = 2 };

struct CellSet {
  std::vector<double> rho;          ///< (C + 1,) rad, increasing
  std::vector<double> upper;        ///< (C, 2) row-major: constant, sine; rad/m
  std::vector<double> lower;        ///< (C, 2)
  std::vector<CellKind> kind;       ///< (C,)
  std::vector<BoundStatus> status;  ///< (C,)

  size_t size() const { return status.size(); }
  bool empty() const { return status.empty(); }
  /// The certificates of one side: upper for Upper, lower for Lower.
  const std::vector<double>& side(BoundSide s) const { return s == BoundSide::Upper ? upper : lower; }
  bool certified(size_t c) const { return status[c] == BoundStatus::Ok; }
  bool all_certified() const {
    for (BoundStatus s : status)
      if (s != BoundStatus::Ok) return false;
    return true;
  }
  /// The certificate of cell c of one side at rho, given s = sin(rho).
  double line_at(BoundSide side_of, size_t c, double sin_rho) const {
    const std::vector<double>& k = side(side_of);
    return k[2 * c] + k[2 * c + 1] * sin_rho;
  }
  /// Empty when the arrays agree (C >= 1 cells, rho of C + 1 nodes; or all
  /// five empty), else what does not, e.g. "3 statuses for 4 cells".
  std::string shape_error() const {
    if (rho.empty() && upper.empty() && lower.empty() && kind.empty() && status.empty()) return {};
    if (rho.size() < 2) return std::to_string(rho.size()) + " rho nodes (at least 2)";
    const size_t c = rho.size() - 1;
    const auto has = [c](size_t n, size_t per, const char* what) {
      return n == per * c ? std::string()
                          : std::to_string(n) + " " + what + " for " + std::to_string(c) + " cells";
    };
    for (const std::string& e : {has(upper.size(), 2, "upper coefficients"), has(lower.size(), 2, "lower coefficients"),
                                 has(kind.size(), 1, "kinds"), has(status.size(), 1, "statuses")})
      if (!e.empty()) return e;
    return {};
  }
  /// Appends b, whose first node must be this set's last (or this set empty):
  /// the shared node is kept once.
  void append(const CellSet& b) {
    if (b.rho.empty()) return;
    rho.insert(rho.end(), b.rho.begin() + (rho.empty() ? 0 : 1), b.rho.end());
    upper.insert(upper.end(), b.upper.begin(), b.upper.end());
    lower.insert(lower.end(), b.lower.begin(), b.lower.end());
    kind.insert(kind.end(), b.kind.begin(), b.kind.end());
    status.insert(status.end(), b.status.begin(), b.status.end());
  }
};

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
