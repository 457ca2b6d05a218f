#include "outer/outer_envelope.h"
#include "pullbounds/angles.h"

#include "cells/cell_solver.h"
#include "cells/float_certificates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds::solve {

OuterEnvelope outer_envelope(const mechanics::OuterSet& set, const std::vector<double>& rho,
                             const std::vector<double>& inner_lo, const std::vector<double>& inner_hi,
                             const std::vector<BoundStatus>& inner_status, const OuterOptions& options) {
  const size_t n = rho.size();
  if (n < 2 || inner_lo.size() != n || inner_hi.size() != n || inner_status.size() != n)
    throw std::invalid_argument("outer_envelope: need >= 2 nodes and one inner value per node");
  for (size_t j = 0; j + 1 < n; ++j)
    if (!(rho[j + 1] > rho[j]) || !(rho[j + 1] - rho[j] < 0.5 * kPi))
      throw std::invalid_argument("outer_envelope: rho must increase in steps < pi/2");
  OuterEnvelope e;
  e.lower.assign(n - 1, 0.0);
  e.upper.assign(n - 1, 0.0);
  e.status.assign(n - 1, BoundStatus::Ok);
  OuterSolver solver(options);
  for (size_t c = 0; c + 1 < n; ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j : {c, c + 1})
      if (inner_status[j] == BoundStatus::Ok) {
        lo = std::min(lo, inner_lo[j]);
        hi = std::max(hi, inner_hi[j]);
      }
    if (!(lo <= hi)) lo = hi = 0.0;  // no inner value: any start is valid
    const OuterResult r = solver.solve(set, rho[c], rho[c + 1], lo, hi);
    e.status[c] = r.status;
    e.lower[c] = r.outer_lo;
    e.upper[c] = r.outer_hi;
    e.evaluations += r.evaluations;
    if (r.status == BoundStatus::Failed && e.message.empty()) e.message = r.message;
  }
  return e;
}

namespace {

constexpr double kZeroOfSin = 1e-9;  // |sin| at a node this small: the node is a zero (as cell_solver.cpp)
// Cells touching a zero are halved until their sine speed is below this (the
// excess of the sine form is first order in it; each halving adds one cell).
constexpr double kOuterSineTouchSpeed = 0.05;
// Other cells try the sine form where |sin| <= this on the cell.
constexpr double kOuterSineMaxSin = 0.5;

struct OuterCellBuilder {
  const mechanics::OuterSet& set;
  OuterSolver solver;
  OuterCells& out;
  double lo_offset = 0.0, hi_offset = 0.0;  // last constant cell: outer bound beyond its start (signed), rad/m
  // The last constant cells' ends and bounds (rad, rad/m), oldest first: where
  // three of the current cell's width precede it without a gap, the
  // quadratic through their bounds (at the cells' midpoints) predicts its
  // own. Each side starts from whichever of the two predictions (this one,
  // or the inner value plus the last offset) missed by less lately (a
  // running mean of the misses): on the acrylic bench contact the quadratic
  // is the better one for fraction 0.25 (median miss 3.7 tolerances against
  // 24), the offset for the exact class (7.6 against 17).
  double miss_offset[2] = {0.0, 0.0}, miss_quadratic[2] = {0.0, 0.0};  // lower, upper
  struct Done {
    double a, b, lo, hi;
  };
  Done history[3] = {};
  int history_size = 0;

  // The quadratic prediction of the cell [a, b]'s bounds; false when the
  // three cells before it are not of its width or not contiguous with it.
  bool predict(double a, double b, double& lo, double& hi) const {
    if (history_size < 3) return false;
    const double w = b - a;
    double next = a;
    for (int k = 2; k >= 0; --k) {
      const Done& d = history[k];
      if (d.b != next || std::abs((d.b - d.a) - w) > 1e-9 * w) return false;
      next = d.a;
    }
    // Equal steps: the quadratic through three values extrapolates to 3 y2 - 3 y1 + y0.
    lo = 3.0 * history[2].lo - 3.0 * history[1].lo + history[0].lo;
    hi = 3.0 * history[2].hi - 3.0 * history[1].hi + history[0].hi;
    return std::isfinite(lo) && std::isfinite(hi);
  }
  void remember(double a, double b, double lo, double hi) {
    if (history_size == 3) {
      history[0] = history[1];
      history[1] = history[2];
      history_size = 2;
    }
    history[history_size++] = Done{a, b, lo, hi};
  }

  void emit(double b, const double up[2], const double lo[2], CellKind kind, BoundStatus st) {
    out.cells.rho.push_back(b);
    out.cells.upper.insert(out.cells.upper.end(), {up[0], up[1]});
    out.cells.lower.insert(out.cells.lower.end(), {lo[0], lo[1]});
    out.cells.kind.push_back(kind);
    out.cells.status.push_back(st);
    if (st == BoundStatus::Failed && out.message.empty()) out.message = "outer cell failed";
  }

  // Cell [a, b]; the grid already ends at a.
  void cell(double a, double b, double lo_start, double hi_start, int splits) {
    const double zero[2] = {0.0, 0.0};
    const bool za = std::abs(std::sin(a)) <= kZeroOfSin, zb = std::abs(std::sin(b)) <= kZeroOfSin;
    // Sine forms are tried where sin is small (|sin| <= kOuterSineMaxSin on the
    // cell); elsewhere the constant form is the tighter anyway.
    const double smax = std::max(std::abs(std::sin(a)), std::abs(std::sin(b)));
    const bool positive = std::sin(0.5 * (a + b)) > 0.0;
    if (za || zb) {
      const OuterSolver::SineResult sr = solver.solve_sine(set, a, b, kOuterSineTouchSpeed);
      out.evaluations += sr.evaluations;
      const double sine_up[2] = {0.0, positive ? sr.nu_hi : sr.nu_lo};
      const double sine_lo[2] = {0.0, positive ? sr.nu_lo : sr.nu_hi};
      if (sr.applicable && sr.status != BoundStatus::Failed) {
        ++out.sine_cells;
        emit(b, sine_up, sine_lo, CellKind::Sine, sr.status);
        return;
      }
      if (splits < kMaxOuterSineSplits && !(za && zb)) {
        const double m = 0.5 * (a + b);
        // The half at the zero is split again; the other half is an ordinary cell.
        cell(a, m, lo_start, hi_start, za ? splits + 1 : kMaxOuterSineSplits);
        cell(m, b, lo_start, hi_start, zb ? splits + 1 : kMaxOuterSineSplits);
        return;
      }
      if (out.message.empty()) out.message = "outer cell at a zero of sin: the sine form does not apply: " + sr.message;
      emit(b, zero, zero, CellKind::Constant, BoundStatus::Failed);
      return;
    }
    // Start where the neighbouring cell put the outer bound relative to its
    // start (the discretisation offset varies slowly with rho): fewer
    // expansions. Any start is valid; this only changes the work.
    const double lo_by_offset = lo_start - lo_offset, hi_by_offset = hi_start + hi_offset;
    double lo_by_quadratic = lo_by_offset, hi_by_quadratic = hi_by_offset;
    const bool quadratic = predict(a, b, lo_by_quadratic, hi_by_quadratic);
    const double lo_guess = quadratic && miss_quadratic[0] < miss_offset[0] ? lo_by_quadratic : lo_by_offset;
    const double hi_guess = quadratic && miss_quadratic[1] < miss_offset[1] ? hi_by_quadratic : hi_by_offset;
    const OuterResult r = solver.solve(set, a, b, std::min(lo_guess, hi_guess), std::max(lo_guess, hi_guess));
    out.evaluations += r.evaluations;
    if (r.status == BoundStatus::Ok && quadratic) {
      miss_offset[0] = 0.5 * (miss_offset[0] + std::abs(r.outer_lo - lo_by_offset));
      miss_offset[1] = 0.5 * (miss_offset[1] + std::abs(r.outer_hi - hi_by_offset));
      miss_quadratic[0] = 0.5 * (miss_quadratic[0] + std::abs(r.outer_lo - lo_by_quadratic));
      miss_quadratic[1] = 0.5 * (miss_quadratic[1] + std::abs(r.outer_hi - hi_by_quadratic));
    }
    if (r.status == BoundStatus::Ok) {
      // Signed: in the fraction class the continuum's bound can lie inside
      // the discrete one (outer_solver.h), and a start clamped to the inner
      // value then missed by the whole difference.
      hi_offset = r.outer_hi - hi_start;
      lo_offset = lo_start - r.outer_lo;
      remember(a, b, r.outer_lo, r.outer_hi);
    } else {
      history_size = 0;
    }
    if (r.status != BoundStatus::Ok) {
      if (r.status == BoundStatus::Failed && out.message.empty()) out.message = r.message;
      emit(b, zero, zero, CellKind::Constant, r.status);
      return;
    }
    double up[2] = {r.outer_hi, 0.0}, lo[2] = {r.outer_lo, 0.0};
    CellKind kind = CellKind::Constant;
    if (smax <= kOuterSineMaxSin) {
      // The sine form beats the constant one on a side where k1 (sin(a) +
      // sin(b)) / 2 beats the constant (the comparison below): its break-even
      // nu is each side's target, so a side that cannot beat it costs one
      // certificate instead of a search.
      const double ss = std::sin(a) + std::sin(b);
      OuterSineTargets targets;
      const double up_even = 2.0 * r.outer_hi / ss, lo_even = 2.0 * r.outer_lo / ss;
      targets.nu_hi = positive ? up_even : lo_even;
      targets.nu_lo = positive ? lo_even : up_even;
      const OuterSolver::SineResult sr = solver.solve_sine(set, a, b, std::numeric_limits<double>::infinity(), targets);
      out.evaluations += sr.evaluations;
      if (sr.applicable && sr.status == BoundStatus::Ok) {
        const double sine_up = positive ? sr.nu_hi : sr.nu_lo, sine_lo = positive ? sr.nu_lo : sr.nu_hi;
        if (sine_up * ss < 2.0 * r.outer_hi) {
          up[0] = 0.0;
          up[1] = sine_up;
          kind = CellKind::Sine;
        }
        if (sine_lo * ss > 2.0 * r.outer_lo) {
          lo[0] = 0.0;
          lo[1] = sine_lo;
          kind = CellKind::Sine;
        }
        if (kind != CellKind::Constant) ++out.sine_cells;
      }
    }
    emit(b, up, lo, kind, BoundStatus::Ok);
  }
};

}  // namespace

OuterCells outer_cells(const mechanics::OuterSet& set, const std::vector<double>& rho,
                       const std::vector<double>& start_lo, const std::vector<double>& start_hi,
                       const OuterOptions& options) {
  const size_t n = rho.size();
  if (n < 2 || start_lo.size() != n - 1 || start_hi.size() != n - 1)
    throw std::invalid_argument("outer_cells: need >= 2 nodes and one start per cell");
  for (size_t j = 0; j + 1 < n; ++j)
    if (!(rho[j + 1] > rho[j]) || !(rho[j + 1] - rho[j] < 0.5 * kPi))
      throw std::invalid_argument("outer_cells: rho must increase in steps < pi/2");
  OuterCells out;
  OuterCellBuilder b{set, OuterSolver(options), out};
  out.cells.rho.push_back(rho[0]);
  for (size_t c = 0; c + 1 < n; ++c) {
    double lo = start_lo[c], hi = start_hi[c];
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) lo = hi = 0.0;
    b.cell(rho[c], rho[c + 1], lo, hi, 0);
  }
  cells::round_certificates_to_float(out.cells);  // stored compressible (float_certificates.h)
  return out;
}

}  // namespace pullbounds::solve
