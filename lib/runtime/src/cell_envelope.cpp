#include "pullbounds/cell_envelope.h"

#include "pullbounds/angles.h"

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

CellEnvelope::CellEnvelope(const std::vector<double>& rho, const std::vector<double>& cert,
                           const std::vector<int32_t>& status, Side side)
    : side_(side) {
  const size_t n = rho.size() < 2 ? 0 : rho.size() - 1;
  if (n == 0 || n > kMaxCells) throw std::invalid_argument("cell envelope: need 1.." + std::to_string(kMaxCells) + " cells");
  if (cert.size() != 2 * n || status.size() != n)
    throw std::invalid_argument("cell envelope: " + std::to_string(n) + " cells need " + std::to_string(2 * n) +
                                " coefficients and " + std::to_string(n) + " statuses");
  for (size_t j = 0; j <= n; ++j)
    if (!std::isfinite(rho[j]) || (j > 0 && !(rho[j] > rho[j - 1])))
      throw std::invalid_argument("cell envelope: the cell grid must be finite and strictly increasing");
  if (!(std::abs(rho.front() + kPi) <= kGridEndSlack && std::abs(rho.back() - kPi) <= kGridEndSlack))
    throw std::invalid_argument("cell envelope: the cell grid must span [-pi, pi]");
  for (double v : cert)
    if (!std::isfinite(v)) throw std::invalid_argument("cell envelope: non-finite cell coefficient");
  for (int32_t s : status)
    if (s != 0) return;  // an uncertified cell: no envelope (empty)
  const double sigma = side == Side::Upper ? 1.0 : -1.0;
  auto at = [&](size_t c, double r) { return cert[2 * c] + cert[2 * c + 1] * std::sin(r); };
  // V_j: the stricter (sigma-larger) of the two cells' certificates at node j;
  // the end nodes are one node of the circle.
  std::vector<double> V(n + 1);
  for (size_t j = 1; j < n; ++j) V[j] = sigma * std::max(sigma * at(j - 1, rho[j]), sigma * at(j, rho[j]));
  V[0] = V[n] = sigma * std::max(sigma * at(0, rho[0]), sigma * at(n - 1, rho[n]));
  rho_ = rho;
  coef_.resize(4 * n);
  for (size_t c = 0; c < n; ++c) {
    const double w = rho[c + 1] - rho[c];
    // Ramps on the safe side (>= 0 after sigma): rounding in V - u cannot flip them.
    const double a = sigma * std::max(0.0, sigma * (V[c] - at(c, rho[c])));
    const double b = sigma * std::max(0.0, sigma * (V[c + 1] - at(c, rho[c + 1])));
    coef_[4 * c] = cert[2 * c];
    coef_[4 * c + 1] = cert[2 * c + 1];
    coef_[4 * c + 2] = a;
    coef_[4 * c + 3] = b;
    slope_ = std::max(slope_, std::abs(cert[2 * c + 1]) + std::abs(b - a) / w);
    magnitude_ = std::max(magnitude_, std::abs(cert[2 * c]) + std::abs(cert[2 * c + 1]) + std::abs(a) + std::abs(b));
  }
  // Buckets: uniform over the grid, each pointing at the cell holding its start.
  const size_t nb = std::min<size_t>(4 * n, size_t{1} << 20);
  bucket_.resize(nb);
  bucket_scale_ = static_cast<double>(nb) / (rho.back() - rho.front());
  size_t c = 0;
  for (size_t k = 0; k < nb; ++k) {
    const double start = rho.front() + static_cast<double>(k) / bucket_scale_;
    while (c + 1 < n && rho[c + 1] <= start) ++c;
    bucket_[k] = static_cast<uint32_t>(c);
  }
}

size_t CellEnvelope::cell_of(double r) const {
  const size_t n = rho_.size() - 1;
  const double x = (r - rho_.front()) * bucket_scale_;
  size_t k = x <= 0.0 ? 0 : static_cast<size_t>(x);
  if (k >= bucket_.size()) k = bucket_.size() - 1;
  size_t c = bucket_[k];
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
  if (curves.cell_rho.empty()) return e;  // schema 1.x: no cells
  const bool upper = side == CellEnvelope::Side::Upper;
  e.inner = CellEnvelope(curves.cell_rho, upper ? curves.cell_upper : curves.cell_lower, curves.cell_status, side);
  if (curves.dominates == "outer") {
    e.outer = CellEnvelope(curves.outer_cell_rho, upper ? curves.outer_cell_upper : curves.outer_cell_lower,
                           curves.outer_cell_status, side);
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
