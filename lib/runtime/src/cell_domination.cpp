#include "pullbounds/cell_domination.h"

#include "pullbounds/angles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds {
namespace {

// |sin| at or below this marks a kink point of the series (rho = 0 or +-pi as doubles).
constexpr double kKinkSine = kPullLineSine;

// f and its one-sided derivative at rho (from the right when `right`).
// FourierSeries::evaluate is exact away from the kinks; at a kink
// (|sin rho| <= 1e-15, where it returns the smooth part's slope) the kink
// terms' one-sided slopes are added: d|sin(rho/2)|/drho = +-cos(rho/2)/2 and
// d|cos(rho/2)|/drho = -+sin(rho/2)/2, the sign that of the factor just to
// that side (sin((rho + e)/2) ~ e cos(rho/2)/2, cos((rho + e)/2) ~ -e sin(rho/2)/2).
void value_slope(const FourierSeries& f, double rho, bool right, double& v, double& d) {
  const auto e = f.evaluate(rho);
  v = e.value;
  d = e.derivative;
  if (std::abs(std::sin(rho)) > kKinkSine) return;
  const double sh = std::sin(0.5 * rho), ch = std::cos(0.5 * rho);
  const double dir = right ? 1.0 : -1.0;
  if (std::abs(sh) < std::abs(ch)) {  // a zero of sin(rho/2): the |sin| kink
    const double sgn = dir * (ch > 0 ? 1.0 : -1.0);
    d += f.kink_zero * sgn * 0.5 * ch;
  } else {  // a zero of cos(rho/2): the |cos| kink
    const double sgn = -dir * (sh > 0 ? 1.0 : -1.0);
    d += f.kink_pi * sgn * (-0.5 * sh);
  }
}

bool kink_inside(double a, double b) {
  for (double k = std::ceil(a / kPi); k * kPi <= b; k += 1.0) {
    const double z = k * kPi;
    if (z > a && z < b && std::abs(std::sin(z)) < 1.0 && std::abs(z - a) > 1e-12 && std::abs(z - b) > 1e-12)
      return true;
  }
  return false;
}

struct Checker {
  const FourierSeries& f;
  BoundSide side;
  double k0, k1, M2, slack;
  int max_depth, max_failures;
  DominationReport& rep;

  // h and its one-sided slope at rho.
  void h_at(double rho, bool right, double& h, double& dh) const {
    double v, d;
    value_slope(f, rho, right, v, d);
    const double c = k0 + k1 * std::sin(rho), dc = k1 * std::cos(rho);
    if (side == BoundSide::Upper) {
      h = v - c;
      dh = d - dc;
    } else {
      h = c - v;
      dh = dc - d;
    }
  }

  void check(double s, double t, double hs, double ds, double ht, double dt, int depth) {
    ++rep.intervals;
    const double w = t - s;
    const double interp = std::min(hs, ht) - M2 * w * w / 8.0;
    const double left = std::min(hs, hs + ds * w - 0.5 * M2 * w * w);
    const double right = std::min(ht, ht - dt * w - 0.5 * M2 * w * w);
    const double bound = std::max({interp, left, right});
    if (bound >= -slack) {
      rep.min_margin = std::min(rep.min_margin, bound);
      return;
    }
    if (depth >= max_depth || std::min(hs, ht) < -slack) {
      // An end point itself below, or the bisection limit: a proven-or-not failure here.
      rep.ok = false;
      rep.min_margin = std::min(rep.min_margin, bound);
      if (static_cast<int>(rep.failures.size()) < max_failures) rep.failures.push_back({s, t, -slack - bound});
      return;
    }
    const double m = 0.5 * (s + t);
    double hm, dm;
    h_at(m, true, hm, dm);  // smooth inside: either side
    check(s, m, hs, ds, hm, dm, depth + 1);
    if (static_cast<int>(rep.failures.size()) >= max_failures) return;
    check(m, t, hm, dm, ht, dt, depth + 1);
  }
};

}  // namespace

double series_curvature_bound(const FourierSeries& f) {
  double m = 0.0;
  for (int k = 1; k <= f.order(); ++k) m += static_cast<double>(k) * k * (std::abs(f.a[k]) + std::abs(f.b[k]));
  return m + 0.25 * (std::abs(f.kink_zero) + std::abs(f.kink_pi));
}

DominationReport check_domination(const FourierSeries& f, BoundSide side, const CellSet& cells,
                                  const DominationOptions& options) {
  const auto& rho = cells.rho;
  const auto& cert = cells.side(side);
  if (cells.empty() || !cells.shape_error().empty())
    throw std::invalid_argument("check_domination: cell arrays do not match in size");
  DominationReport rep;
  rep.min_margin = std::numeric_limits<double>::infinity();
  const double M2f = series_curvature_bound(f);
  for (size_t c = 0; c + 1 < rho.size(); ++c) {
    if (!cells.certified(c)) continue;
    const double a = rho[c], b = rho[c + 1];
    if (!(b > a) || kink_inside(a, b)) throw std::invalid_argument("check_domination: a cell is empty or holds a kink");
    Checker ck{f, side, cert[2 * c], cert[2 * c + 1], M2f + std::abs(cert[2 * c + 1]), options.slack,
               options.max_depth, options.max_failures, rep};
    double ha, da, hb, db;
    ck.h_at(a, true, ha, da);
    ck.h_at(b, false, hb, db);
    ck.check(a, b, ha, da, hb, db, 0);
    if (static_cast<int>(rep.failures.size()) >= options.max_failures) break;
  }
  if (!std::isfinite(rep.min_margin)) rep.min_margin = 0.0;
  return rep;
}

}  // namespace pullbounds
