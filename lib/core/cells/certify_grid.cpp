#include "cells/certify_grid.h"

#include "cells/float_certificates.h"

#include "solve/fast_solver.h"

#include <algorithm>
#include <stdexcept>

namespace pullbounds::cells {

namespace {

// The cells of a certificate as stored (coefficients of non-Ok cells zero;
// the others rounded outward to float32 values: float_certificates.h).
CellSet to_cell_set(const solve::CellCertificate& cert) {
  CellSet s;
  s.rho = cert.rho;
  const size_t n = cert.cells.size();
  s.upper.assign(2 * n, 0.0);
  s.lower.assign(2 * n, 0.0);
  s.kind.assign(n, CellKind::Constant);
  s.status.assign(n, BoundStatus::Ok);
  for (size_t c = 0; c < n; ++c) {
    const solve::CellResult& cell = cert.cells[c];
    s.status[c] = cell.status;
    s.kind[c] = cell.kind;
    if (cell.status != BoundStatus::Ok) continue;
    s.upper[2 * c] = cell.upper.constant;
    s.upper[2 * c + 1] = cell.upper.sine;
    s.lower[2 * c] = cell.lower.constant;
    s.lower[2 * c + 1] = cell.lower.sine;
  }
  round_certificates_to_float(s);
  return s;
}

}  // namespace

GridCertificate certify_grid(const mechanics::SupportSet& set, const std::vector<double>& rho,
                             const std::vector<double>& omega_lo, const std::vector<double>& omega_hi,
                             const std::vector<BoundStatus>& status, double tolerance) {
  if (omega_lo.size() != rho.size() || omega_hi.size() != rho.size() || status.size() != rho.size())
    throw std::invalid_argument("certify_grid: one point value and status per node expected");
  const std::vector<double> grid = solve::refine_for_sine_cells(set, rho);
  solve::NodeValues nodes;
  solve::FastSolver fast(solve::FastOptions{tolerance});
  size_t j = 0;
  for (double x : grid) {
    while (j < rho.size() && rho[j] < x) ++j;
    if (j < rho.size() && rho[j] == x) {
      nodes.omega_lo.push_back(omega_lo[j]);
      nodes.omega_hi.push_back(omega_hi[j]);
      nodes.status.push_back(status[j]);
    } else {
      const solve::BoundResult b = fast.solve(set, x);
      nodes.omega_lo.push_back(b.omega_lo);
      nodes.omega_hi.push_back(b.omega_hi);
      nodes.status.push_back(b.status);
    }
  }
  solve::CellOptions options;
  options.tolerance = std::max(tolerance, kCellRootTolerance);
  const solve::CellCertificate cert = solve::certify_cells(set, grid, options, &nodes);
  GridCertificate out;
  out.cells = to_cell_set(cert);
  out.evaluations = cert.evaluations;
  out.cover_lps = cert.cover_lps;
  out.unproven = cert.unproven_covers;
  return out;
}

}  // namespace pullbounds::cells
