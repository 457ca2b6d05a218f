#pragma once
/// \file
/// Comparing two tables number by number: which object / contact / class / rho
/// differ and by how much. Used by pullbounds-diff and the nightly job.

#include "pullbounds/table.h"

#include <string>
#include <vector>
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct TableDifference {
  std::string where;   ///< "rect1/contact_003/exact/omega_hi[17] (rho = -2.83)"
  double a = 0, b = 0; ///< the two values (rad/m), NaN where one side is missing
  double delta = 0;    ///< |a - b|, inf for structural differences
};

struct TableDiffReport {
  std::vector<TableDifference> beyond;  ///< differences above the tolerance (capped list)
  size_t compared = 0;                  ///< numbers compared
  size_t beyond_count = 0;              ///< all differences above the tolerance
  double max_delta = 0;
};

/// Compares every number the runtime uses: the samples, the fits (as
/// functions on the sample grid), the certified cells (their bounds as
/// functions of rho, at the ends and middle of every piece of the two tables'
/// merged cell grid) and the outer cells.
TableDiffReport diff_tables(const Table& a, const Table& b, double tolerance, size_t max_listed = 50);

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
