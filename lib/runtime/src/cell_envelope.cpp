#include "pullbounds/cell_envelope.h"

#include "pullbounds/angles.h"
#include "pullbounds/node_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace pullbounds {
namespace {

constexpr double kGridEndSlack = 1e-9;       // rad: the grid must span [-pi, pi] to this
constexpr size_t kMaxCells = size_t{1} << 26;  // far beyond any table (MIT: ~3500 per curve)
constexpr double kEps = std::numeric_limits<double>::epsilon();

}  // namespace

CellEnvelope::CellEnvelope(const CellSet& cells, Side side) : side_(side) {
  const std::vector<double>& rho = cells.rho;
  const std::vector<double>& cert = cells.side(side);
  const size_t n = rho.size() < 2 ? 0 : rho.size() - 1;
  if (n == 0 || n > kMaxCells) throw std::invalid_argument("cell envelope: need 1.." + std::to_string(kMaxCells) + " cells");
  if (const std::string e = cells.shape_error(); !e.empty()) throw std::invalid_argument("cell envelope: " + e);
  for (size_t j = 0; j <= n; ++j)
    if (!std::isfinite(rho[j]) || (j > 0 && !(rho[j] > rho[j - 1])))
      throw std::invalid_argument("cell envelope: the cell grid must be finite and strictly increasing");
  if (!(std::abs(rho.front() + kPi) <= kGridEndSlack && std::abs(rho.back() - kPi) <= kGridEndSlack))
    throw std::invalid_argument("cell envelope: the cell grid must span [-pi, pi]");
  for (double v : cert)
    if (!std::isfinite(v)) throw std::invalid_argument("cell envelope: non-finite cell coefficient");
  if (!cells.all_certified()) return;  // an uncertified cell: no envelope (empty)
  const double sigma = side == Side::Upper ? 1.0 : -1.0;
  // Each cell's certificate at its two ends, and V_j: the stricter
  // (sigma-larger) of the two cells' at node j (the end nodes are one node).
  std::vector<double> ua(n), ub(n);
  for (size_t c = 0; c < n; ++c) {
    ua[c] = cert[2 * c] + cert[2 * c + 1] * std::sin(rho[c]);
    ub[c] = cert[2 * c] + cert[2 * c + 1] * std::sin(rho[c + 1]);
  }
  const std::vector<double> V = detail::join_at_nodes(ua, ub, sigma);
  rho_ = rho;
  coef_.resize(4 * n);
  for (size_t c = 0; c < n; ++c) {
    const double w = rho[c + 1] - rho[c];
    // Ramps on the safe side (>= 0 after sigma): rounding in V - u cannot flip them.
    const double a = sigma * std::max(0.0, sigma * (V[c] - ua[c]));
    const double b = sigma * std::max(0.0, sigma * (V[c + 1] - ub[c]));
    coef_[4 * c] = cert[2 * c];
    coef_[4 * c + 1] = cert[2 * c + 1];
    coef_[4 * c + 2] = a;
    coef_[4 * c + 3] = b;
    slope_ = std::max(slope_, std::abs(cert[2 * c + 1]) + std::abs(b - a) / w);
    magnitude_ = std::max(magnitude_, std::abs(cert[2 * c]) + std::abs(cert[2 * c + 1]) + std::abs(a) + std::abs(b));
  }
  buckets_ = detail::NodeBuckets(rho, size_t{1} << 20);
}

size_t CellEnvelope::cell_of(double r) const {
  const size_t n = rho_.size() - 1;
  size_t c = buckets_.start(r);
  while (c + 1 < n && r > rho_[c + 1]) ++c;
  while (c > 0 && r < rho_[c]) --c;
  return c;
}

namespace {
// rho wrapped into [r0, r1] (the grid spans the circle: r1 = r0 + 2 pi).
double wrapped(double rho, double r0, double r1) {
  double r = rho;
  if (r < r0 || r > r1) r -= 2.0 * kPi * std::floor((r - r0) / (2.0 * kPi));
  return std::clamp(r, r0, r1);
}
}  // namespace

double CellEnvelope::curvature_at(double rho) const {
  return std::abs(coef_[4 * cell_of(wrapped(rho, rho_.front(), rho_.back())) + 1]);
}

double CellEnvelope::value(double rho) const {
  const double r = wrapped(rho, rho_.front(), rho_.back());
  const size_t c = cell_of(r);
  const double* k = &coef_[4 * c];
  const double w = rho_[c + 1] - rho_[c];
  const double t = (r - rho_[c]) / w;
  const double e = k[0] + k[1] * std::sin(r) + k[2] * (1.0 - t) + k[3] * t;
  // One allowance for the whole curve (not per cell), so that E stays continuous.
  const double pad = 1e-12 * (1.0 + magnitude_) + slope_ * 8.0 * kEps * (1.0 + std::abs(rho));
  return side_ == Side::Upper ? e + pad : e - pad;
}

CellEnvelopes proven_envelopes(const BoundCurves& curves, CellEnvelope::Side side) {
  CellEnvelopes e;
  if (curves.cells.empty()) return e;  // schema 1.x: no cells
  e.inner = CellEnvelope(curves.cells, side);
  if (curves.dominates == Dominates::Outer) {
    e.outer = CellEnvelope(curves.outer_cells, side);
    // The cell bound must hold for the continuous object too: without the
    // outer envelope the inner one alone does not, so neither is used.
    if (e.outer.empty()) e.inner = CellEnvelope();
  }
  return e;
}

CertifiedCurve::CertifiedCurve(const BoundCurves& curves, Side side, int cells) : side_(side) {
  if (!curves.feasible)
    throw EmptyClassError("class '" + curves.class_key + "' is empty at this contact: no bounds");
  fit_ = TabulatedCurve(side == Side::Upper ? curves.upper : curves.lower, side, cells);
  CellEnvelopes e = proven_envelopes(curves, side);
  inner_ = std::move(e.inner);
  outer_ = std::move(e.outer);
}

}  // namespace pullbounds
