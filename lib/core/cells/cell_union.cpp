#include "cells/cell_union.h"

#include "mechanics/sin_range.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds::fit {

namespace {

void check(const CellSet& s, const char* name) {
  if (s.empty()) throw std::invalid_argument(std::string("unite_cells: set ") + name + " is empty");
  if (const std::string e = s.shape_error(); !e.empty())
    throw std::invalid_argument(std::string("unite_cells: set ") + name + ": " + e);
  for (size_t i = 0; i < s.size(); ++i)
    if (!(s.rho[i + 1] > s.rho[i]))
      throw std::invalid_argument(std::string("unite_cells: set ") + name + "'s grid does not increase");
}

// The chord of the max (upper) or min of the given lines over [s_lo, s_hi].
void chord(const double* lines[2], int count, double s_lo, double s_hi, BoundSide side, double& k0, double& k1) {
  const bool upper = side == BoundSide::Upper;
  const double dir = upper ? 1.0 : -1.0;
  double m_lo = -dir * std::numeric_limits<double>::infinity(), m_hi = m_lo;
  for (int i = 0; i < count; ++i) {
    const double v_lo = lines[i][0] + lines[i][1] * s_lo, v_hi = lines[i][0] + lines[i][1] * s_hi;
    m_lo = upper ? std::max(m_lo, v_lo) : std::min(m_lo, v_lo);
    m_hi = upper ? std::max(m_hi, v_hi) : std::min(m_hi, v_hi);
  }
  if (s_hi > s_lo) {
    k1 = (m_hi - m_lo) / (s_hi - s_lo);
    k0 = m_lo - k1 * s_lo;
  } else {
    k1 = 0.0;
    k0 = upper ? std::max(m_lo, m_hi) : std::min(m_lo, m_hi);
  }
  const double out = dir * std::numeric_limits<double>::infinity();
  // Outwards by ulps until both end values are on the safe side in floating point.
  for (int guard = 0; guard < 64 && dir * (k0 + k1 * s_lo - m_lo) < 0.0; ++guard) {
    if (s_lo == 0.0) break;  // k0 = m_lo exactly there
    k0 = std::nextafter(k0, out);
  }
  for (int guard = 0; guard < 64 && dir * (k0 + k1 * s_hi - m_hi) < 0.0; ++guard) {
    if (s_hi > 0.0) k1 = std::nextafter(k1, out);
    else if (s_hi < 0.0) k1 = std::nextafter(k1, -out);
    else k0 = std::nextafter(k0, out);
  }
  // The k1 steps above can fail: where |s_hi| is so small that an ulp of k1
  // does not move k1 s_hi past an ulp of k0 (s_hi = sin(-pi) = -1.2e-16 at
  // the grid's end), and where s_lo < 0 < s_hi, since turning the line about
  // s = 0 to lift the s_hi end lowers the s_lo end. Then move the line out by
  // the deficit, doubling while rounding absorbs it: k0 lifts both ends
  // alike; with s_lo = 0 (whose value k0 = m_lo is exact, and a line through
  // 0 at s = 0 must stay so) k1 turns it about that end. Lines that were
  // safe after the ulp steps are not touched.
  for (int guard = 0; guard < 64; ++guard) {
    const double deficit = std::max(dir * (m_lo - (k0 + k1 * s_lo)), dir * (m_hi - (k0 + k1 * s_hi)));
    if (!(deficit > 0.0)) break;
    const double step = std::ldexp(deficit, guard);
    if (s_lo == 0.0) k1 += dir * step / s_hi;
    else k0 += dir * step;
  }
}

}  // namespace

CellSet unite_cells(const CellSet& a, const CellSet& b) {
  check(a, "a");
  check(b, "b");
  const auto& ra = a.rho;
  const auto& rb = b.rho;
  if (ra.front() != rb.front() || ra.back() != rb.back())
    throw std::invalid_argument("unite_cells: the two grids span different rho ranges");
  CellSet u;
  std::merge(ra.begin(), ra.end(), rb.begin(), rb.end(), std::back_inserter(u.rho));
  u.rho.erase(std::unique(u.rho.begin(), u.rho.end()), u.rho.end());
  size_t ca = 0, cb = 0;
  for (size_t i = 0; i + 1 < u.rho.size(); ++i) {
    const double x = u.rho[i], y = u.rho[i + 1];
    while (ra[ca + 1] <= x) ++ca;
    while (rb[cb + 1] <= x) ++cb;
    const bool ok_a = a.certified(ca), ok_b = b.certified(cb);
    bool chord_taken = false;
    double s_lo, s_hi;
    mechanics::sin_range(x, y, s_lo, s_hi);
    for (const BoundSide side : {BoundSide::Upper, BoundSide::Lower}) {
      const std::vector<double>& la = a.side(side);
      const std::vector<double>& lb = b.side(side);
      const double* lines[2];
      int count = 0;
      if (ok_a) lines[count++] = la.data() + 2 * ca;
      if (ok_b) lines[count++] = lb.data() + 2 * cb;
      double k0 = 0.0, k1 = 0.0;
      if (count == 1 || (count == 2 && lines[0][0] == lines[1][0] && lines[0][1] == lines[1][1])) {
        k0 = lines[0][0];
        k1 = lines[0][1];
      } else if (count == 2) {
        chord(lines, count, s_lo, s_hi, side, k0, k1);
        chord_taken = true;
      }
      std::vector<double>& out = side == BoundSide::Upper ? u.upper : u.lower;
      out.insert(out.end(), {k0, k1});
    }
    u.status.push_back(ok_a || ok_b ? BoundStatus::Ok : a.status[ca]);
    u.kind.push_back(chord_taken ? CellKind::Affine : ok_a || !ok_b ? a.kind[ca] : b.kind[cb]);
  }
  return u;
}

}  // namespace pullbounds::fit
