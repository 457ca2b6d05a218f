#include "sweep/half_turn.h"

#include "pullbounds/angles.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pullbounds::sweep {

size_t half_turn_split(const std::vector<double>& rho) {
  if (rho.size() < 3 || rho.size() % 2 == 0) return 0;
  const size_t m = (rho.size() - 1) / 2;
  if (rho[m] != 0.0) return 0;
  for (size_t j = 0; j <= m; ++j)
    if (!(std::fabs(rho[j + m] - (rho[j] + kPi)) <= kHalfTurnSlack)) return 0;
  return m;
}

void mirror_point_values(size_t m, std::vector<double>& omega_lo, std::vector<double>& omega_hi,
                         std::vector<BoundStatus>& status) {
  const size_t n = 2 * m + 1;
  if (m == 0 || omega_lo.size() != n || omega_hi.size() != n || status.size() != n)
    throw std::invalid_argument("mirror_point_values: 2m + 1 values per array expected");
  for (size_t j = m + 1; j < n; ++j) {
    omega_lo[j] = 0.0 - omega_hi[j - m];  // 0.0 - x: +0 for x = 0, not -0
    omega_hi[j] = 0.0 - omega_lo[j - m];
    status[j] = status[j - m];
  }
}

CellSet mirror_cells(const CellSet& first_half, const std::vector<double>& grid, size_t m) {
  if (m == 0 || half_turn_split(grid) != m)
    throw std::invalid_argument("mirror_cells: the grid is not symmetric under the half turn at m");
  if (!first_half.shape_error().empty() || first_half.empty())
    throw std::invalid_argument("mirror_cells: first half: " + first_half.shape_error());
  const std::vector<double>& e = first_half.rho;
  if (e.front() != grid.front() || e.back() != grid[m])
    throw std::invalid_argument("mirror_cells: the first half's cells do not span [grid[0], grid[m]]");
  const size_t c = first_half.size();
  CellSet out = first_half;
  out.rho.reserve(2 * c + 1);
  out.upper.reserve(4 * c);
  out.lower.reserve(4 * c);
  // Each end's image: the grid's node where e is a node (walked in order), else fl(e + pi).
  size_t j = 0;
  for (size_t k = 1; k <= c; ++k) {
    while (j < m && grid[j] < e[k]) ++j;
    const double image = grid[j] == e[k] ? grid[j + m] : e[k] + kPi;
    if (!(std::fabs(image - (e[k] + kPi)) <= kHalfTurnSlack) || !(image > out.rho.back()))
      throw std::invalid_argument("mirror_cells: the image of the cell end " + std::to_string(e[k]) +
                                  " is out of order or too far from it plus pi");
    out.rho.push_back(image);
  }
  if (out.rho.back() != grid[2 * m]) throw std::invalid_argument("mirror_cells: the mirrored cells do not end at grid[2m]");
  for (size_t k = 0; k < c; ++k) {
    out.upper.push_back(0.0 - first_half.lower[2 * k]);
    out.upper.push_back(first_half.lower[2 * k + 1]);
    out.lower.push_back(0.0 - first_half.upper[2 * k]);
    out.lower.push_back(first_half.upper[2 * k + 1]);
    out.kind.push_back(first_half.kind[k]);
    out.status.push_back(first_half.status[k]);
  }
  return out;
}

}  // namespace pullbounds::sweep
