#include "pullbounds/linear_bound.h"

#include "pullbounds/angles.h"
#include "pullbounds/cell_domination.h"
#include "pullbounds/cell_envelope.h"
#include "pullbounds/node_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pullbounds {
namespace {

constexpr double kMergeNodes = 1e-13;  // rad: nodes closer than this are one node
constexpr double kFlowNudge = 1e-12;   // relative safety move of every flow result

double coefficient_sum(const FourierSeries& f) {
  double s = std::abs(f.kink_zero) + std::abs(f.kink_pi);
  for (size_t k = 0; k < f.a.size(); ++k) s += std::abs(f.a[k]) + std::abs(f.b[k]);
  return s;
}

// log1p(x) / x and expm1(y) / y, both 1 at 0 (the flow's distance and
// position without cancellation when q is tiny).
double log1p_ratio(double x) { return x == 0.0 ? 1.0 : std::log1p(x) / x; }
double expm1_ratio(double y) { return y == 0.0 ? 1.0 : std::expm1(y) / y; }

}  // namespace

LinearBound::LinearBound(const BoundCurves& curves, Side side, int grid) : side_(side) {
  if (!curves.feasible) throw EmptyClassError("class '" + curves.class_key + "' is empty at this contact: no bounds");
  if (grid < 16 || grid > (1 << 20) || (grid & (grid - 1)) != 0)
    throw std::invalid_argument("LinearBound: grid = " + std::to_string(grid) + ": must be a power of two in 16..2^20");
  const bool upper = side == Side::Upper;
  const double sigma = upper ? 1.0 : -1.0;
  const FourierSeries& f = upper ? curves.upper : curves.lower;
  const CellEnvelopes envelopes =
      proven_envelopes(curves, upper ? CellEnvelope::Side::Upper : CellEnvelope::Side::Lower);
  const CellEnvelope &inner = envelopes.inner, &outer = envelopes.outer;
  uses_cells_ = !inner.empty();
  // Nodes: the uniform grid and every cell node, merged.
  std::vector<double> all;
  for (int j = 0; j <= grid; ++j) all.push_back(j == grid ? kPi : -kPi + 2.0 * kPi * j / grid);
  all[static_cast<size_t>(grid / 2)] = 0.0;
  for (const CellEnvelope* e : {&inner, &outer})
    if (!e->empty())
      for (double r : e->grid())
        if (r > -kPi && r < kPi) all.push_back(r);
  std::sort(all.begin(), all.end());
  x_.clear();
  for (double r : all)
    if (x_.empty() || r - x_.back() > kMergeNodes) x_.push_back(r);
  if (kPi - x_.back() <= kMergeNodes) x_.back() = kPi;
  else x_.push_back(kPi);
  const size_t n = x_.size() - 1;
  // Per interval the lower (sigma-smaller) of two valid lines, as its end values.
  const double m2 = series_curvature_bound(f);
  // Round-off, and the fit's kinks at 0 and +-pi should a merged node sit up
  // to kMergeNodes beside them (slope jumps |kink_zero|, |kink_pi|).
  const double fit_pad = 1e-12 * (1.0 + coefficient_sum(f)) +
                         2.0 * kMergeNodes * (std::abs(f.kink_zero) + std::abs(f.kink_pi));
  const double straddle = 4.0 * kMergeNodes * std::max(inner.empty() ? 0.0 : inner.max_slope(),
                                                       outer.empty() ? 0.0 : outer.max_slope());
  // The fit and the envelopes at every node, once (both continuous there).
  std::vector<double> fv(n + 1), iv, ov;
  for (size_t j = 0; j <= n; ++j) fv[j] = f.value(x_[j]);
  auto node_values = [&](const CellEnvelope& e, std::vector<double>& out) {
    if (e.empty()) return;
    out.resize(n + 1);
    for (size_t j = 0; j <= n; ++j) out[j] = e.value(x_[j]);
  };
  if (uses_cells_) {
    node_values(inner, iv);
    node_values(outer, ov);
  }
  std::vector<double> la(n), lb(n);
  for (size_t c = 0; c < n; ++c) {
    const double a = x_[c], b = x_[c + 1], w = b - a, mid = 0.5 * (a + b);
    const double mf = m2 * w * w / 8.0 + fit_pad;
    double fa = fv[c] + sigma * mf, fb = fv[c + 1] + sigma * mf;
    if (uses_cells_) {
      auto lifted = [&](const CellEnvelope& e, const std::vector<double>& ev, double& ea, double& eb) {
        ea = ev[c];
        eb = ev[c + 1];
        const double me = e.curvature_at(mid) * w * w / 8.0 + 1e-12 * (1.0 + std::abs(ea) + std::abs(eb)) + straddle;
        ea += sigma * me;
        eb += sigma * me;
      };
      double ea, eb;
      lifted(inner, iv, ea, eb);
      if (!outer.empty()) {
        double oa, ob;
        lifted(outer, ov, oa, ob);
        ea = sigma * std::max(sigma * ea, sigma * oa);
        eb = sigma * std::max(sigma * eb, sigma * ob);
      }
      if (sigma * (ea + eb) < sigma * (fa + fb)) {
        fa = ea;
        fb = eb;
      }
    }
    la[c] = fa;
    lb[c] = fb;
  }
  v_ = detail::join_at_nodes(la, lb, sigma);
  for (double v : v_)
    if (!std::isfinite(v)) throw std::invalid_argument("LinearBound: non-finite bound (fit or cells)");
  // The distance to cross each whole piece, where P keeps one sign on it
  // (forward for P > 0, backward for P < 0; the same formula as advance's).
  cross_.assign(n, -1.0);
  for (size_t c = 0; c < n; ++c) {
    const double w = x_[c + 1] - x_[c];
    if (v_[c] > 0.0 && v_[c + 1] > 0.0) cross_[c] = w / v_[c] * log1p_ratio((v_[c + 1] - v_[c]) / v_[c]);
    if (v_[c] < 0.0 && v_[c + 1] < 0.0) cross_[c] = -w / v_[c + 1] * log1p_ratio((v_[c] - v_[c + 1]) / v_[c + 1]);
  }
  buckets_ = detail::NodeBuckets(x_, size_t{1} << 22);
}

// forward: the piece [x_c, x_c+1) holding r; backward: (x_c, x_c+1].
size_t LinearBound::piece_of(double r, bool forward) const {
  const size_t n = x_.size() - 1;
  size_t c = buckets_.start(r);
  while (c > 0 && r < x_[c]) --c;
  while (c + 1 < n && r >= x_[c + 1]) ++c;
  if (!forward && c > 0 && r == x_[c]) --c;
  return c;
}

double LinearBound::value(double rho) const {
  double r = rho;
  if (r < -kPi || r > kPi) r -= 2.0 * kPi * std::floor((r + kPi) / (2.0 * kPi));
  r = std::clamp(r, -kPi, kPi);
  const size_t c = piece_of(r, true);
  const double t = (r - x_[c]) / (x_[c + 1] - x_[c]);
  return v_[c] + (v_[c + 1] - v_[c]) * t;
}

double LinearBound::advance(double rho, double length, long* pieces) const {
  if (!(length >= 0.0) || !std::isfinite(rho)) throw std::invalid_argument("LinearBound::advance: bad rho or length");
  if (length == 0.0) return rho;
  const size_t n = x_.size() - 1;
  double turns = std::floor((rho + kPi) / (2.0 * kPi));
  double r = std::clamp(rho - 2.0 * kPi * turns, -kPi, kPi);
  // The flow from r inside piece c over distance s (P(r) = p, slope q),
  // kept inside the piece (it never leaves it: callers checked).
  auto flow = [&](size_t c, double p, double s) {
    const double q = (v_[c + 1] - v_[c]) / (x_[c + 1] - x_[c]);
    return std::clamp(r + p * s * expm1_ratio(q * s), x_[c], x_[c + 1]);
  };
  double remaining = length;
  long walked = 0;
  // First the piece holding r (r may be inside it).
  size_t c = piece_of(r, true);
  double p = v_[c] + (v_[c + 1] - v_[c]) * ((r - x_[c]) / (x_[c + 1] - x_[c]));
  if (p != 0.0) {
    const bool forward = p > 0.0;
    if (!forward) c = piece_of(r, false);
    const double max_walk = 64.0 * static_cast<double>(n) + 64.0;
    for (bool first = true;; first = false) {
      if (++walked > max_walk) throw std::runtime_error("LinearBound::advance: more than 64 turns in one segment");
      const double pe = forward ? v_[c + 1] : v_[c];
      if (!(pe * p > 0.0)) {  // P reaches 0 in this piece: the flow approaches that zero
        r = flow(c, p, remaining);
        break;
      }
      const double e = forward ? x_[c + 1] : x_[c];
      const bool at_node = !first || r == (forward ? x_[c] : x_[c + 1]);
      // From a node the whole piece's distance is tabulated (cross_).
      const double tau = at_node ? cross_[c] : (e - r) / p * log1p_ratio((pe - p) / p);  // >= 0
      if (!(tau < remaining)) {
        r = flow(c, p, remaining);
        break;
      }
      remaining -= tau;
      p = pe;
      if (forward) {
        if (c + 1 == n) {  // +pi: continue from -pi, one turn on
          c = 0;
          turns += 1.0;
          r = x_[0];
        } else {
          r = x_[++c];
        }
      } else {
        if (c == 0) {
          c = n - 1;
          turns -= 1.0;
          r = x_[n];
        } else {
          r = x_[c--];
        }
      }
    }
  }
  if (pieces) *pieces += walked;
  const double out = r + 2.0 * kPi * turns;
  const double nudge = kFlowNudge * (1.0 + std::abs(out));
  return side_ == Side::Upper ? out + nudge : out - nudge;
}

}  // namespace pullbounds
