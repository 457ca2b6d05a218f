#pragma once
// Test helper: a CellSet (pullbounds/cell_set.h) from a grid, one side's
// certificates (k0, k1 per cell) used for both sides, and integer statuses
// (0 certified), as the tests write them by hand.

#include "pullbounds/cell_set.h"

#include <cstdint>
#include <vector>

namespace pullbounds::testing {

inline CellSet cells_of(const std::vector<double>& rho, const std::vector<double>& cert,
                        const std::vector<int32_t>& status) {
  CellSet s;
  s.rho = rho;
  s.upper = cert;
  s.lower = cert;
  s.kind.assign(status.size(), CellKind::Constant);
  for (int32_t v : status) s.status.push_back(static_cast<BoundStatus>(v));
  return s;
}

}  // namespace pullbounds::testing
