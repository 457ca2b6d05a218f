#include "cells/cell_solver.h"
#include "cells/cor_arc.h"
#include "cells/cor_interpolation.h"
#include "cells/level_lifts.h"
#include "cells/node_problem.h"
#include "cells/node_root.h"
#include "pullbounds/angles.h"

#include "mechanics/moment.h"
#include "mechanics/moment_curvature.h"
#include "mechanics/sin_range.h"
#include "solve/fast_solver.h"
#include "solve/frame_problem.h"
#include "solve/monotone_root.h"
#include "solve/omega_cover.h"
#include "lp/three_row_simplex.h"
#include "lp/weak_dual_bound.h"

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds::solve {
namespace {
using namespace cells_detail;

// Refinement stops a cell's final form early only when the levels put it
// beyond the split threshold by more than this (relative, and absolute in
// rad/m): far above the rounding of the line's evaluation (1e-12 relative),
// so a cell near the threshold is always finished and judged as before.
constexpr double kBeyondMargin = 1e-9;

double region_reach(const geometry::Region& region, const Vec2& contact) {
  double r = 0.0;
  for (const auto& p : region)
    for (const Vec2& v : p.vertices) r = std::max(r, (v - contact).norm());
  return r;
}

class Certifier {
 public:
  Certifier(const mechanics::SupportSet& set, const std::vector<double>& rho, const CellOptions& options,
            const NodeValues* nodes)
      : set_(set), rho_(rho), options_(options), fast_(FastOptions{options.tolerance}) {
    if (nodes) {
      point_lo_ = nodes->omega_lo;
      point_hi_ = nodes->omega_hi;
      point_status_ = nodes->status;
    } else {
      for (double r : rho) add_point(r);
    }
    d_ = (set.cop - set.contact).norm();
    R_cor_ = region_reach(set.cor_region, set.contact);

  }

  // Cells, then adaptive halving of the constant cells whose excess over the
  // point values at their ends exceeds the tolerance (CellOptions), up to
  // max_refine_depth halvings of an original cell, and up to max_gross_depth
  // for cells still grossly loose. Only the nodes next to a split cell are
  // solved again (node_cache_). A cell E times over its tolerance is halved
  // ceil(log4 E) times at once (within max_refine_depth): its excess (slope
  // times width plus the lifts, ~ width^2) falls at most 4x per halving, so
  // one-at-a-time halving would reach that depth too, solving every
  // intermediate grid's nodes on the way.
  CellCertificate run_adaptive() {
    std::vector<int> depth(rho_.size() - 1, 0);
    long evaluations = 0, covers = 0, cover_lps = 0, unproven = 0, abandoned = 0, abandon_mismatches = 0;
    for (;;) {
      CellCertificate out = run();
      evaluations += out.evaluations;
      covers += out.covers;
      cover_lps += out.cover_lps;
      unproven += out.unproven_covers;
      out.evaluations = 0;
      std::vector<int> split(out.cells.size(), 0);  // halvings this pass
      std::vector<char> final_form(out.cells.size(), 0);  // affine_cell already run on this pass's nodes
      bool any = false;
      for (size_t c = 0; c < out.cells.size(); ++c) {
        CellResult& cell = out.cells[c];
        if (cell.status != BoundStatus::Ok || cell.kind != CellKind::Constant ||
            depth[c] >= std::max(options_.max_refine_depth, options_.max_gross_depth))
          continue;
        const double hi = std::max(point_hi_[c], point_hi_[c + 1]), lo = std::min(point_lo_[c], point_lo_[c + 1]);
        double excess = std::max(cell.upper.constant - hi, lo - cell.lower.constant);
        const double scale = std::max(std::abs(hi), std::abs(lo));
        const double tol = depth[c] < options_.max_refine_depth
                               ? options_.refine_tolerance + options_.refine_relative * scale
                               : options_.gross_excess + options_.gross_relative * scale;
        if (!(excess > tol)) continue;
        // The constant form is loose; the final (affine) form may not be: it
        // follows the slope and, where the COR carries mass, interpolates it
        // (cells/cor_interpolation.h). Judge that form, at the ends and at
        // the midpoint (a point solve, kept for the split).
        // The most halvings this pass may make, and the excess beyond which
        // it makes them all: then the final form need not be finished. The
        // excess judged is the final form's where a line replaces a side,
        // and the constant form's (`excess`, against the larger point value)
        // where none does; the levels bound only the first from below, so
        // the constant form's must be beyond too.
        const bool jumps = depth[c] < options_.max_refine_depth && tol > 0.0;
        const int most = jumps ? options_.max_refine_depth - depth[c] : 1;
        // Halvings of a cell whose excess e exceeds tol: ceil(log4(e / tol)), 1 to `most`.
        const auto halvings = [&](double e) {
          return jumps ? std::clamp(static_cast<int>(std::ceil(0.5 * std::log2(e / tol))), 1, most) : 1;
        };
        const double beyond = (jumps ? tol * std::pow(4.0, most - 1) : tol) * (1.0 + kBeyondMargin) + kBeyondMargin;
        const bool may_abandon = options_.abandon_split_cells && excess > beyond;
        bool decided = false;
        if (options_.affine_levels > 0) {
          decided = affine_cell(c, out, may_abandon ? beyond : kInf);
          abandoned += decided;
          final_form[c] = 1;
          if (!decided && cell.kind != CellKind::Constant) {
            excess = final_excess(c, cell);
            if (!(excess > tol)) continue;
          }
        }
        any = true;
        split[c] = decided ? most : halvings(excess);
        if (decided && options_.verify_abandoned) {
          // Finish the cell as if it had not been abandoned (on the same node
          // roots and point values) and compare the decision; the cell is
          // split either way, so its form is restored.
          const CellResult saved = cell;
          affine_cell_uncached(c, solve_node(c, out), solve_node(c + 1, out), out, kInf);
          const double finished = cell.kind != CellKind::Constant ? final_excess(c, cell) : excess;
          abandon_mismatches += (finished > tol ? halvings(finished) : 0) != split[c];
          cell = saved;
        }
      }
      if (!any) {
        if (options_.affine_levels > 0) {
          for (size_t c = 0; c < out.cells.size(); ++c)
            if (!final_form[c]) affine_cell(c, out);
        }
        out.rho = rho_;
        out.evaluations += evaluations;
        out.covers = covers;
        out.cover_lps = cover_lps;
        out.unproven_covers = unproven;
        out.abandoned = abandoned;
        out.abandon_mismatches = abandon_mismatches;
        return out;
      }
      std::vector<double> rho;
      std::vector<double> lo, hi;
      std::vector<BoundStatus> st;
      std::vector<int> dep;
      for (size_t c = 0; c + 1 < rho_.size(); ++c) {
        rho.push_back(rho_[c]);
        lo.push_back(point_lo_[c]);
        hi.push_back(point_hi_[c]);
        st.push_back(point_status_[c]);
        if (!split[c]) {
          dep.push_back(depth[c]);
          continue;
        }
        // 2^h pieces, their nodes by repeated halving (the same arithmetic as
        // h passes of single halvings), in increasing order.
        std::vector<double> nodes{rho_[c], rho_[c + 1]};
        for (int h = 0; h < split[c]; ++h) {
          std::vector<double> finer{nodes.front()};
          for (size_t k = 0; k + 1 < nodes.size(); ++k) {
            finer.push_back(0.5 * (nodes[k] + nodes[k + 1]));
            finer.push_back(nodes[k + 1]);
          }
          nodes = std::move(finer);
        }
        for (size_t k = 1; k + 1 < nodes.size(); ++k) {
          const BoundResult b = point_solve(nodes[k]);
          rho.push_back(nodes[k]);
          lo.push_back(b.omega_lo);
          hi.push_back(b.omega_hi);
          st.push_back(b.status);
        }
        for (size_t k = 0; k + 1 < nodes.size(); ++k) dep.push_back(depth[c] + split[c]);
      }
      rho.push_back(rho_.back());
      lo.push_back(point_lo_.back());
      hi.push_back(point_hi_.back());
      st.push_back(point_status_.back());
      rho_ = std::move(rho);
      point_lo_ = std::move(lo);
      point_hi_ = std::move(hi);
      point_status_ = std::move(st);
      depth = std::move(dep);
    }
  }

  // A point solve at rho, remembered: the refinement's midpoint checks
  // become nodes when their cell is split.
  BoundResult point_solve(double rho) {
    const auto hit = point_cache_.find(rho);
    if (hit != point_cache_.end()) return hit->second;
    const BoundResult b = fast_.solve(set_, rho);
    point_cache_.emplace(rho, b);
    return b;
  }

  // The largest distance of cell c's bounds beyond the point values at its
  // two ends and its midpoint (rad/m; the midpoint skipped where its solve
  // did not succeed).
  double final_excess(size_t c, const CellResult& cell) {
    const double ra = rho_[c], rb = rho_[c + 1], mid = 0.5 * (ra + rb);
    double e = std::max(std::max(cell.upper.at(ra) - point_hi_[c], point_lo_[c] - cell.lower.at(ra)),
                        std::max(cell.upper.at(rb) - point_hi_[c + 1], point_lo_[c + 1] - cell.lower.at(rb)));
    const BoundResult m = point_solve(mid);
    if (m.status == BoundStatus::Ok)
      e = std::max(e, std::max(cell.upper.at(mid) - m.omega_hi, m.omega_lo - cell.lower.at(mid)));
    return e;
  }

  CellCertificate run() {
    CellCertificate out;
    const size_t ncell = rho_.size() - 1;
    out.cells.resize(ncell);
    // Cells touching a zero of sin take the sine form (a constant one would
    // contradict omega = 0 there); other cells near a zero, where the sine
    // form's conditions hold, get it as a candidate beside the constant form
    // and keep, per side, whichever is tighter at the cell's ends.
    std::vector<char> constant(ncell, 0);
    std::vector<CellResult> sine_candidate(ncell);
    std::vector<char> has_sine(ncell, 0);
    for (size_t c = 0; c < ncell; ++c) {
      const bool touches = is_sine_cell(c);
      const bool one_sign = std::sin(rho_[c]) * std::sin(rho_[c + 1]) > 0.0;
      if (!touches && !one_sign) {
        constant[c] = 1;
        continue;
      }
      CellResult r;
      if (!sine_cell(c, r, out)) {
        constant[c] = 1;
        continue;
      }
      if (r.status == BoundStatus::InfeasibleClass) return all_infeasible(out);
      if (touches) {
        out.cells[c] = r;
      } else {
        sine_candidate[c] = r;
        has_sine[c] = r.status == BoundStatus::Ok;
        constant[c] = 1;
      }
    }
    std::vector<NodeRoot> node(rho_.size());
    std::vector<char> need(rho_.size(), 0);
    for (size_t c = 0; c < ncell; ++c)
      if (constant[c]) need[c] = need[c + 1] = 1;
    for (size_t j = 0; j < rho_.size(); ++j) {
      if (!need[j]) continue;
      node[j] = solve_node(j, out);
      if (node[j].status == BoundStatus::InfeasibleClass) return all_infeasible(out);
    }
    for (size_t c = 0; c < ncell; ++c) {
      if (!constant[c]) continue;
      CellResult& r = out.cells[c];
      r.kind = CellKind::Constant;
      const NodeRoot &a = node[c], &b = node[c + 1];
      if (a.status != BoundStatus::Ok || b.status != BoundStatus::Ok) {
        r.status = BoundStatus::Failed;
        if (out.message.empty()) out.message = a.status != BoundStatus::Ok ? a.message : b.message;
        continue;
      }
      double slo, shi;
      sin_range(rho_[c], rho_[c + 1], slo, shi);
      const double W_lo = std::min(0.0, -2.0 * shi / d_), W_hi = std::max(0.0, -2.0 * slo / d_);
      r.upper = {std::min(std::max(a.hi, b.hi), W_hi), 0.0};
      r.lower = {std::max(std::min(a.lo, b.lo), W_lo), 0.0};
      r.status = BoundStatus::Ok;
      if (has_sine[c]) {
        // Both forms hold on the whole cell; keep the tighter per side (by the sum at the ends).
        const CellResult& sc = sine_candidate[c];
        const double x0 = rho_[c], x1 = rho_[c + 1];
        if (sc.upper.at(x0) + sc.upper.at(x1) < r.upper.at(x0) + r.upper.at(x1)) {
          r.upper = sc.upper;
          r.kind = CellKind::Sine;
        }
        if (sc.lower.at(x0) + sc.lower.at(x1) > r.lower.at(x0) + r.lower.at(x1)) {
          r.lower = sc.lower;
          r.kind = CellKind::Sine;
        }
      }
    }
    return out;
  }

 private:
  // A cell one of whose ends is a zero of sin (rho = 0 or +-pi, to the threshold):
  // sin keeps one sign on the open cell.
  bool is_sine_cell(size_t c) const {
    return std::abs(std::sin(rho_[c])) <= kSineCellThreshold || std::abs(std::sin(rho_[c + 1])) <= kSineCellThreshold;
  }

  CellCertificate& all_infeasible(CellCertificate& out) {
    for (auto& c : out.cells) {
      c = CellResult{};
      c.status = BoundStatus::InfeasibleClass;
    }
    out.message.clear();
    return out;
  }

  // Returns false when the sine relaxation's conditions fail (the caller falls back).
  bool sine_cell(size_t c, CellResult& r, CellCertificate& out) {
    const double a = rho_[c], b = rho_[c + 1], w = b - a;
    const double S = std::max(std::abs(std::sin(a)), std::abs(std::sin(b)));
    // The first condition below is scale-free (d / (2 S) > R_cor); tested
    // here without the frame, with a relative margin far above the scaled
    // form's rounding, it rejects the cells away from the zeros of sin
    // before their frame is built. Where the margin does not decide, the
    // scaled test decides as before, so the result is unchanged.
    if (d_ / (2.0 * S) < R_cor_ * (1.0 - 1e-9)) return false;
    const FrameProblem fp = make_frame_problem(set_, a);
    const double L = fp.scale, dh = d_ / L;
    const int n = fp.size();
    // The two conditions first: they fail on every cell away from the zeros
    // of sin (S large), and the arcs below cost a pass over the points.
    if (!(dh / (2.0 * S) > R_cor_ / L)) return false;  // the COR could enter the region
    const double numax = 2.0 / dh;  // |nu| <= 2 / d (scaled)
    std::vector<double> radius(static_cast<size_t>(n));
    double rmax = 0.0;
    for (int i = 0; i < n; ++i) rmax = std::max(rmax, radius[i] = mechanics::norm_up(fp.x1[i], fp.x2[i]));
    if (!(numax * S * rmax < kSineCellMaxSpeed)) return false;
    std::vector<double> A_hi(static_cast<size_t>(n)), A_lo(static_cast<size_t>(n)), B(static_cast<size_t>(n));
    const double cw = std::cos(w), sw = std::sin(w);
    for (int i = 0; i < n; ++i) {
      const double x = fp.x1[i], y = fp.x2[i], rr = radius[i];
      const mechanics::Box box = mechanics::turned_arc_box(x, y, cw, sw, true, rr);  // the arc over the cell
      const double ymax = std::max(std::abs(box.ylo), std::abs(box.yhi));
      const double ymin = (box.ylo <= 0 && box.yhi >= 0) ? 0.0 : std::min(std::abs(box.ylo), std::abs(box.yhi));
      A_hi[i] = ymax * ymax;
      A_lo[i] = ymin * ymin;
      B[i] = S * rr;
    }

    std::vector<double> x(fp.x1), y(fp.x2), cap(static_cast<size_t>(n), set_.mass_cap), cost(static_cast<size_t>(n)),
        dcost(static_cast<size_t>(n));
    auto sine_eval = [&](ThreeRowSimplex& lp, bool upper, double nu) {
      {
        const double u = -nu;  // >= 0 on the bracket
        const double sign = upper ? -1.0 : 1.0;
        for (int i = 0; i < n; ++i) {
          double q, dq;
          if (upper) {
            const double f = 1.0 / (1.0 - B[i] * u);
            q = u * A_hi[i] * f * f * f + kCellRoundoff;
            dq = -A_hi[i] * (f * f * f + 3.0 * B[i] * u * f * f * f * f);
          } else {
            const double f = 1.0 / (1.0 + B[i] * u);
            q = u * A_lo[i] * f * f * f - kCellRoundoff;
            dq = -A_lo[i] * (f * f * f - 3.0 * B[i] * u * f * f * f * f);
          }
          cost[i] = sign * q;
          dcost[i] = sign * dq;
        }
        const ThreeRowSimplex::Columns cols{x.data(), y.data(), cap.data(), n};
        const auto st = lp.solve(cols, cost.data(), Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2), dcost.data());
        if (st == ThreeRowSimplex::Status::Infeasible) return RootEval{false, true, 0, 0};
        if (st != ThreeRowSimplex::Status::Optimal) return RootEval{false, false, 0, 0};
        return RootEval{true, false, sign * lp.objective() - dh, sign * lp.second_dot()};
      }
    };
    RootSearch search;
    search.tolerance = options_.tolerance * L;
    search.max_evaluations = options_.max_evaluations;
    int evals = 0;
    double nu_hi = 0.0, nu_lo = 0.0;
    for (int side = 0; side < 2; ++side) {
      const bool upper = side == 0;
      ThreeRowSimplex& lp = upper ? lp_hi_ : lp_lo_;
      auto eval = [&](double nu) { return sine_eval(lp, upper, nu); };
      const RootEval at_end = eval(-numax);
      ++evals;
      if (!at_end.ok) {
        r.status = at_end.infeasible ? BoundStatus::InfeasibleClass : BoundStatus::Failed;
        out.evaluations += evals;
        if (!at_end.infeasible && out.message.empty()) out.message = "LP failed in a sine cell";
        return true;
      }
      if (upper && at_end.value < 0) {  // the bisector bound says this cannot happen
        r.status = BoundStatus::Failed;
        if (out.message.empty()) out.message = "sine cell: relaxed moment negative at the bisector bound";
        out.evaluations += evals;
        return true;
      }
      double root = -numax;  // Lower with a non-positive value there: clamped to the bisector bound
      if (upper || at_end.value > 0) {
        const RootOutcome o = find_monotone_root(eval, upper ? RootEnd::Upper : RootEnd::Lower, -numax, 0.0, true,
                                                 true, NAN, search, evals);
        if (o.status != BoundStatus::Ok) {
          r.status = o.status;
          if (out.message.empty()) out.message = o.message;
          out.evaluations += evals;
          return true;
        }
        root = o.root;
      }
      (upper ? nu_hi : nu_lo) = root / L;
    }
    out.evaluations += evals;
    r.kind = CellKind::Sine;
    r.status = BoundStatus::Ok;
    const bool positive = std::sin(0.5 * (a + b)) > 0;
    r.upper = {0.0, positive ? nu_hi : nu_lo};
    r.lower = {0.0, positive ? nu_lo : nu_hi};
    return true;
  }

  // Affine certificates for one cell (see the header): per side whose bound
  // is still the constant max of the two node roots, the lifted end problems
  // of THIS cell (arcs and lifts over [rho_c, rho_c+1] only) are evaluated at
  // levels between the inner and the outer root; each level gives a linear
  // condition in t on where the root is below it, and the tightest line in
  // sin(rho) above the resulting staircase replaces the constant when it is
  // tighter (by the sum at the ends). Any doubt (COR breakpoint inside the
  // levels' range, a failed LP, sin not monotone on the cell, a clamped
  // constant) keeps the constant form, which stays valid.
  // The affine form of cell c, remembered: it depends only on the cell's
  // ends, its node roots and its current form (the end problems carry the
  // cell's own arc), so a refinement pass that leaves them as they were
  // gets the same result without solving again.
  //
  // `beyond` (rad/m; infinity: never): once the levels show that the final
  // form will lie more than this above the point value at an end of the
  // cell, the work stops and true is returned (the cell is left partly
  // done: the caller splits it). See the staircase argument at the abort.
  bool affine_cell(size_t c, CellCertificate& out, double beyond = kInf) {
    CellResult& r = out.cells[c];
    if (r.status != BoundStatus::Ok || is_sine_cell(c)) return false;  // cells at 0 and pi keep vanishing there
    const double ra = rho_[c], rb = rho_[c + 1];
    if (!mechanics::sin_monotone(ra, rb)) return false;
    const NodeRoot na = solve_node(c, out), nb = solve_node(c + 1, out);  // cached: the cell's own roots
    if (na.status != BoundStatus::Ok || nb.status != BoundStatus::Ok) return false;
    const AffineKey key{ra, rb, na.lo, na.hi, nb.lo, nb.hi, r.upper.constant, r.upper.sine, r.lower.constant, r.lower.sine};
    const auto hit = affine_cache_.find(key);
    if (hit != affine_cache_.end()) {
      r = hit->second;
      return false;
    }
    if (affine_cell_uncached(c, na, nb, out, beyond)) return true;
    affine_cache_.emplace(key, r);
    return false;
  }

  bool affine_cell_uncached(size_t c, const NodeRoot& na, const NodeRoot& nb, CellCertificate& out, double beyond) {
    CellResult& r = out.cells[c];
    const double ra = rho_[c], rb = rho_[c + 1], w = rb - ra;
    // Each end in its own scaled frame (the scales agree to round-off; every
    // value below is converted back to rad/m and metres).
    struct End {
      FrameProblem fp;
      NodeProblem& prob;
      std::vector<Piece> pieces;
    };
    End ends[2] = {{make_frame_problem(set_, ra), end_problem_[0], {}},
                   {make_frame_problem(set_, rb), end_problem_[1], {}}};
    double slo, shi;
    sin_range(ra, rb, slo, shi);
    const double W_lo = std::min(0.0, -2.0 * shi / d_), W_hi = std::max(0.0, -2.0 * slo / d_);  // rad/m
    for (int e = 0; e < 2; ++e) {
      End& end = ends[e];
      const double dminus = e == 0 ? 0.0 : w, dplus = e == 0 ? w : 0.0;  // the cell is on a's plus side, b's minus side
      end.prob.prepare(set_, end.fp, dminus, dplus, R_cor_);
      end.pieces = cor_pieces(end.fp, dminus, dplus, W_lo * end.fp.scale, W_hi * end.fp.scale);
    }
    bool affine = false;
    for (int side = 0; side < 2; ++side) {
      const bool upper = side == 0;
      const double sigma = upper ? 1.0 : -1.0;  // y = sigma omega: the bound is an upper bound on y
      const double ya = sigma * (upper ? na.hi : na.lo), yb = sigma * (upper ? nb.hi : nb.lo);
      // The constant form: max of the node roots, clamped to the cell's bracket.
      const double ymax = std::max(ya, yb);
      if (ymax > (upper ? W_hi : -W_lo)) continue;  // clamped: leave the cell as it is
      const double ymin = std::min(ya, yb), spread = ymax - ymin;
      const double step = options_.affine_step + options_.affine_relative * std::abs(ymin);
      // The point values at the ends: the true curve there (no level below
      // the smaller can hold at that end).
      const double pa = sigma * (upper ? point_hi_[c] : point_lo_[c]);
      const double pb = sigma * (upper ? point_hi_[c + 1] : point_lo_[c + 1]);
      const double pmin = std::min(pa, pb), pmax = std::max(pa, pb);
      std::vector<double> level;
      // Levels between the node roots (none when their spread is within a step).
      const int n = spread > step
                        ? static_cast<int>(std::min<double>(options_.affine_levels, std::ceil(spread / step) - 1.0))
                        : 0;
      if (n > 0) {
        // n evenly spaced levels, plus one a quarter step below ymax: the top
        // step (where only ymax is proven) then ends close to the cell's high
        // end, which is what lets the line come down to the curve there.
        for (int k = 1; k <= n; ++k) level.push_back(ymin + spread * k / (n + 1));
        level.push_back(ymax - 0.25 * spread / (n + 1));
      }
      // A spike: a node root far beyond the curve (its lifts must hold
      // on the whole omega range up to the root, and somewhere in it the COR
      // passes a support point, whose moment is then only |g| <= r). Levels
      // between the point values, each with lifts for its own omega, usually
      // prove the curve itself.
      // The top spike level sits two steps above the curve; a ladder of
      // levels 8, 32 and 128 steps above it lets the chain reach it where
      // the lifts of the wide interval above it are too large to prove it
      // directly (each rung's interval is narrower than that whole range).
      const bool spike = options_.spike_levels > 0 && ymax - pmax > 4.0 * step && pmax < ymax;
      if (spike) {
        const int m = options_.spike_levels;
        const double top = std::min(ymin, pmax + 2.0 * step + (pmax - pmin));
        for (int k = 0; k <= m; ++k) level.push_back(pmin + (top - pmin) * k / m);
        for (double rung : {8.0, 32.0, 128.0}) {
          const double y = pmax + rung * step + (pmax - pmin);
          if (y < ymin) level.push_back(y);
        }
      }
      if (level.empty()) continue;
      std::sort(level.begin(), level.end());
      level.erase(std::unique(level.begin(), level.end()), level.end());
      if (!(level.back() < ymax)) continue;
      // Level k carries lifts valid on its omega interval [y_k, y_k+1]
      // (y_n = ymax; shared with its group, cells/level_lifts.h), inside one
      // COR piece at each end: on a COR-free piece
      // the relaxation is non-increasing (lifts constant, as for the node
      // problems), so C_t(y_k) < 0 proves m_max < 0 on [y_k, y_k+1] at
      // rho_t; on a piece with the COR columns the end value is the interval
      // relaxation's bound over [y_k, y_k+1] instead (omega_cover.h). A level holds
      // at t only if every level above it does too (affine_majorant's chain),
      // and above ymax the node relaxations hold: so omega_hi(rho_t) <= y_k.
      // Narrow intervals keep the lifts small where the COR passes a support
      // point at some omega between the curve and the node roots.
      const NodeProblem::Side ps = upper ? NodeProblem::Side::Upper : NodeProblem::Side::Lower;
      const int levels = static_cast<int>(level.size());
      // Top down: a level holds only where the chain above it holds, so once
      // the chain's t-set is empty no lower level can add a step and they
      // are not evaluated (they keep values >= 0: holding nowhere).
      std::vector<double> A(level.size(), 1.0), B(level.size(), 1.0);
      bool ok = true;
      LevelRange chain{0.0, 1.0};
      // The staircase at the cell's ends so far (the lowest level whose chain
      // holds there; ymax above every level). Once an end leaves the chain
      // no lower level can hold there, so the staircase's value there is
      // final, and whatever form this side ends with is at least that high
      // there (the line lies above the staircase, the constant is ymax).
      double stair_a = ymax, stair_b = ymax;
      bool abandon = false;
      // Each end's lifts, computed for levels_per_lift levels at once
      // (cells/level_lifts.h): a level reuses them where they cover its
      // interval. The level's proof needs lifts valid on all of it, so the
      // end problem's own record of its lift range is checked as well (a
      // mistake here would be silent in the cells).
      LiftRange lifts[2];
      const auto lifts_for = [&](int e, double from, double to, int k) {
        const double L = ends[e].fp.scale;
        if (!lifts[e].covers(from, to)) {
          lifts[e] = group_lift_range(level, ymax, static_cast<size_t>(k), options_.levels_per_lift, sigma);
          ends[e].prob.set_range(lifts[e].lo * L, lifts[e].hi * L);
        }
        if (!ends[e].prob.lifts_cover(from * L, to * L))
          throw std::logic_error("certify_cells: an affine level's lifts do not cover its omega interval");
      };
      for (int k = levels; k-- > 0 && ok && !abandon;) {
        const double y0 = level[static_cast<size_t>(k)];
        const double y1 = k + 1 < levels ? level[static_cast<size_t>(k) + 1] : ymax;
        const double from = std::min(sigma * y0, sigma * y1), to = std::max(sigma * y0, sigma * y1);  // rad/m
        // One COR piece holding [from, to] at each end, else the level holds nowhere.
        bool cor[2] = {false, false}, one_piece = true;
        for (int e = 0; e < 2 && one_piece; ++e) {
          const double L = ends[e].fp.scale;
          one_piece = false;
          for (const Piece& p : ends[e].pieces)
            if (p.lo <= from * L && p.hi >= to * L) {
              cor[e] = p.cor;
              one_piece = true;
              break;
            }
        }
        double value[2] = {1.0, 1.0};  // >= 0 at both ends: the level holds for no t
        // Both ends with the COR columns in (uncapped): each end's COR at its
        // own axis, the arc between by the duals' interpolation
        // (cells/cor_interpolation.h) instead of the arc's triangle.
        const bool interpolated = one_piece && cor[0] && cor[1] && options_.cover && !std::isfinite(set_.mass_cap);
        if (interpolated) {
          Eigen::Vector3d pi[2];
          double v[2] = {0.0, 0.0};
          for (int e = 0; e < 2 && ok; ++e) {
            const double L = ends[e].fp.scale;
            lifts_for(e, from, to, k);
            ++out.evaluations;
            ok = relaxed_bound(affine_lp_[e][side], ends[e].prob, ps, from * L, to * L, v[e], true, &pi[e]);
          }
          if (ok) {  // both ends' duals set
            const double r_max = 1.0 / std::min(std::abs(from), std::abs(to));  // metres (from, to one side of 0, nonzero)
            const double axis_sign = from < 0.0 ? 1.0 : -1.0;                   // omega < 0: x_r > 0
            const double penalty = cor_interpolation_penalty(ends[0].fp.frame, ends[1].fp.frame, pi[0].tail<2>(),
                                                             pi[1].tail<2>(), r_max, w, axis_sign);
            for (int e = 0; e < 2; ++e) value[e] = -v[e] * ends[e].fp.scale + penalty;
          }
        }
        for (int e = 0; e < 2 && ok && one_piece && !interpolated; ++e) {
          const double L = ends[e].fp.scale;
          lifts_for(e, from, to, k);
          ++out.evaluations;
          if (cor[e] && options_.cover) {
            // With the COR columns in, the end problem need not be monotone on
            // [from, to] (omega_cover.h): the value that bounds it there is
            // the interval relaxation's, from weak duality (min form V <=
            // sigma-oriented -value on the whole interval).
            double v = 0.0;
            ok = relaxed_bound(affine_lp_[e][side], ends[e].prob, ps, from * L, to * L, v);
            value[e] = -v * L;
            continue;
          }
          const RootEval ev = ends[e].prob.evaluate(affine_lp_[e][side], ps, sigma * y0 * L, cor[e]);
          ok = ev.ok;
          value[e] = sigma * ev.value * L;  // scaled moments are metres / L
        }
        A[static_cast<size_t>(k)] = value[0];
        B[static_cast<size_t>(k)] = value[1];
        const LevelRange r = level_range(value[0], value[1]);
        chain = {std::max(chain.lo, r.lo), std::min(chain.hi, r.hi)};
        if (!chain.empty()) {
          if (chain.lo <= 0.0) stair_a = y0;
          if (chain.hi >= 1.0) stair_b = y0;
        }
        const bool a_final = chain.empty() || chain.lo > 0.0, b_final = chain.empty() || chain.hi < 1.0;
        abandon = (a_final && stair_a - pa > beyond) || (b_final && stair_b - pb > beyond);
        if (chain.empty()) break;
      }
      if (abandon) return true;
      if (!ok) continue;
      const double stepsize = n > 0 ? spread / (n + 1) : step;
      // The line may end above the constant at the cell's high end (the top
      // step reaches ymax just before that end): by about a quarter step when
      // the curve is straight; at most one step is accepted. The neighbouring
      // cell's bound at the shared node is about a step above ymax anyway.
      const AffineBound line = affine_majorant(ra, rb, level, A, B, ymax, ymax + stepsize);
      if (!line.ok) continue;
      // Replace the cell's current form (constant, or sine where that was
      // tighter) only if the line is tighter, by the sum at the ends.
      CellBound& current = upper ? r.upper : r.lower;
      const double now = sigma * (current.at(ra) + current.at(rb));
      if (!(2.0 * line.q0 + line.q1 * (std::sin(ra) + std::sin(rb)) < now)) continue;
      current = CellBound{sigma * line.q0, sigma * line.q1};
      affine = true;
    }
    if (!affine) return false;
    // Kind: sine when a side still has the sine form (constant = 0), else affine.
    const bool sine_left = (r.upper.constant == 0.0 && r.upper.sine != 0.0) || (r.lower.constant == 0.0 && r.lower.sine != 0.0);
    r.kind = sine_left ? CellKind::Sine : CellKind::Affine;
    return false;
  }

  // A proven lower bound v of the min-form interval relaxation of `prob` on
  // the scaled [a, b] (NodeProblem::relaxation, COR columns in): weak
  // duality with the duals of its LP. False when the LP fails.
  // node_only: the COR columns at the node's own axis only, and `duals`
  // (when given) receives the duals the bound used (pi0 as lowered by
  // weak_dual_bound), for cells/cor_interpolation.h.
  bool relaxed_bound(ThreeRowSimplex& lp, NodeProblem& prob, NodeProblem::Side side, double a, double b, double& v,
                     bool node_only = false, Eigen::Vector3d* duals = nullptr) {
    CoverProblem::Relaxation r;
    if (!prob.relaxation(side, a, b, true, r, node_only)) return false;
    if (lp.solve(r.columns, r.cost, r.rhs) != ThreeRowSimplex::Status::Optimal) return false;
    const WeakDualBound bound = weak_dual_bound(r.columns, r.cost, r.rhs, lp.duals());
    v = bound.value - bound.margin;
    if (duals) *duals = Eigen::Vector3d(bound.pi0, lp.duals()[1], lp.duals()[2]);
    return true;
  }

  // Node j's two relaxed roots. The lifts need only hold on the omega range
  // the search relies on: for Upper, [pt, U] with pt the point value
  // omega_hi(rho_j) (the relaxed root is >= it, the relaxation being >= the
  // point problem at rho_j) and U an upper bound already
  // established (at first the bracket end: the bisector bound). The root of a
  // pass is such a U for the next (above it the previous pass showed Mbar < 0,
  // and tighter lifts only lower Mbar), so each pass may shrink the COR
  // segment the curvature bound must avoid. Lower mirrors it.
  NodeRoot solve_node(size_t j, CellCertificate& out) {
    const double rj = rho_[j];
    const double dminus = j > 0 ? rj - rho_[j - 1] : 0.0;
    const double dplus = j + 1 < rho_.size() ? rho_[j + 1] - rj : 0.0;
    const std::array<double, 3> key{rj, dminus, dplus};
    const auto hit = node_cache_.find(key);
    if (hit != node_cache_.end()) return hit->second;
    NodeRoot res = solve_node_uncached(j, rj, dminus, dplus, out);
    node_cache_.emplace(key, res);
    return res;
  }

  NodeRoot solve_node_uncached(size_t j, double rj, double dminus, double dplus, CellCertificate& out) {
    NodeRoot res;
    const FrameProblem fp = make_frame_problem(set_, rj);
    const double L = fp.scale;
    double slo, shi;
    sin_range(rj - dminus, rj + dplus, slo, shi);
    const double dh = d_ / L;
    const double W_lo = std::min(0.0, -2.0 * shi / dh), W_hi = std::max(0.0, -2.0 * slo / dh);  // scaled
    // The node relaxation is >= the point problem at rho_j (E >= 0, its COR
    // arc and bracket contain rho_j's), so its root is beyond the point value.
    if (point_status_[j] != BoundStatus::Ok) {
      res.status = point_status_[j];
      res.message = "point solve at rho = " + std::to_string(rj) + " did not succeed";
      return res;
    }
    double pt_hi = point_hi_[j] * L, pt_lo = point_lo_[j] * L;
    pt_hi = std::clamp(pt_hi, W_lo, W_hi);
    pt_lo = std::clamp(pt_lo, W_lo, W_hi);
    NodeProblem& prob = node_problem_;
    prob.prepare(set_, fp, dminus, dplus, R_cor_);
    const std::vector<Piece> pieces = cor_pieces(fp, dminus, dplus, W_lo, W_hi);
    RootSearch search;
    search.tolerance = options_.tolerance * L;
    search.max_evaluations = options_.max_evaluations;
    int evals = 0;
    double U = W_hi, Lo = W_lo;
    // One pass: the outermost root of the relaxation with lifts for
    // [from, to], proven outermost (omega_cover.h: the pieces are monotone
    // only where the COR columns carry no mass, so the range beyond the root
    // is covered; a covering that does not close gives the range's end).
    // No root in the range: its inner end.
    auto pass = [&](bool upper, double from, double to, double hint, double& root) {
      prob.set_range(from, to);
      const RootOutcome r = outermost_root(prob, upper ? lp_hi_ : lp_lo_,
                                           upper ? NodeProblem::Side::Upper : NodeProblem::Side::Lower, pieces, from,
                                           to, search, evals, hint);
      if (r.status != BoundStatus::Ok) {
        res.status = r.status;
        res.message = "cell node at rho = " + std::to_string(rj) + ": " + r.message;
        return false;
      }
      root = r.root;
      if (options_.cover) {
        const NodeProblem::Side ps = upper ? NodeProblem::Side::Upper : NodeProblem::Side::Lower;
        NodeCover problem(prob, ps, pieces, upper ? lp_hi_ : lp_lo_);
        CoverOptions co;
        co.tolerance = options_.tolerance;
        co.max_lps = options_.cover_max_lps;
        co.max_root_evaluations = options_.max_evaluations;
        const CoverResult c = cover_beyond(problem, prover_, upper ? RootEnd::Upper : RootEnd::Lower, root,
                                           upper ? to : from, problem.jumps(), search.tolerance, co);
        evals += c.lps;
        root = c.end;
        ++out.covers;
        out.cover_lps += c.lps;
        if (!c.proven) ++out.unproven_covers;
      }
      return true;
    };
    for (int side = 0; side < 2; ++side) {
      const bool upper = side == 0;
      // A first pass over the range beyond a guess (the last node's excess
      // over its point value, times kExcessGuess): where it finds no root
      // there, the lifts of the passes below need only hold up to the guess
      // (the chain of docs/theory.md §9: beyond it the wide pass's relaxation
      // is negative), which saves the widest of them.
      const double guess = kExcessGuess * last_excess_[side] * L;  // scaled; 0 before the first node
      const bool guessed = guess > 0.0 && std::isfinite(guess);
      if (guessed) {
        const double from = upper ? pt_hi + guess : Lo, to = upper ? U : pt_lo - guess;
        double root = 0.0;
        if (to > from) {
          if (!pass(upper, from, to, kNaN, root)) {
            out.evaluations += evals;
            return res;
          }
          (upper ? U : Lo) = root;
        }
      }
      // Newton starts where the last node's excess puts the root.
      const double hint = !guessed ? kNaN : upper ? pt_hi + guess / kExcessGuess : pt_lo - guess / kExcessGuess;
      for (int p = 0; p < kLiftPasses; ++p) {
        const double from = upper ? pt_hi : Lo, to = upper ? U : pt_lo;
        if (!(to > from)) break;
        double root = 0.0;
        if (!pass(upper, from, to, p == 0 ? hint : kNaN, root)) {
          out.evaluations += evals;
          return res;
        }
        const double before = to - from;
        (upper ? U : Lo) = root;
        const double after = upper ? U - pt_hi : pt_lo - Lo;
        if (!(after < kLiftPassShrink * before)) break;  // the range no longer shrinks much
      }
      last_excess_[side] = (upper ? U - pt_hi : pt_lo - Lo) / L;
    }
    out.evaluations += evals;
    res.hi = U / L;
    res.lo = Lo / L;
    return res;
  }

  // Pieces of the scaled bracket between COR-arc events, each with its inclusion flag.
  std::vector<Piece> cor_pieces(const FrameProblem& fp, double dminus, double dplus, double W_lo, double W_hi) const {
    const double L = fp.scale;
    const FramePolygons polys = region_in_frame(set_.cor_region, fp.frame);
    std::vector<double> bps;
    for (int side = 0; side < 2; ++side) {
      const CorArc arc{side == 0 ? 0.0 : kPi, dminus, dplus};
      for (double R : arc_event_radii(polys, arc)) {
        if (!(R > 0)) continue;
        const double xr = (side == 0 ? R : -R) / L;  // scaled x_r
        const double w = -1.0 / xr;
        if (w > W_lo && w < W_hi) bps.push_back(w);
      }
    }
    std::sort(bps.begin(), bps.end());
    bps.erase(std::unique(bps.begin(), bps.end()), bps.end());
    std::vector<double> ends{W_lo};
    ends.insert(ends.end(), bps.begin(), bps.end());
    ends.push_back(W_hi);
    std::vector<Piece> pieces;
    for (size_t k = 0; k + 1 < ends.size(); ++k) {
      const double mid = 0.5 * (ends[k] + ends[k + 1]);
      bool cor = false;
      if (mid != 0.0) {
        const double xr = mechanics::rotation_centre(mid) * L;  // unscaled
        const CorArc arc{xr > 0 ? 0.0 : kPi, dminus, dplus};
        cor = arc_meets_region(polys, set_.cor_region, fp.frame, arc, std::abs(xr));
      }
      pieces.push_back({ends[k], ends[k + 1], cor});
    }
    return pieces;
  }

  void add_point(double r) {
    const BoundResult b = fast_.solve(set_, r);
    point_lo_.push_back(b.omega_lo);
    point_hi_.push_back(b.omega_hi);
    point_status_.push_back(b.status);
  }

  const mechanics::SupportSet& set_;
  std::vector<double> rho_;
  CellOptions options_;
  FastSolver fast_;  // point solves at added nodes
  std::map<std::array<double, 3>, NodeRoot> node_cache_;  // (rho_j, d-, d+) -> node roots
  std::map<double, BoundResult> point_cache_;              // point solves at added nodes and midpoints
  using AffineKey = std::array<double, 10>;  // cell ends, node roots, current form
  std::map<AffineKey, CellResult> affine_cache_;
  std::vector<double> point_lo_, point_hi_;  // point solves at the nodes, rad/m
  std::vector<BoundStatus> point_status_;
  double d_ = 0, R_cor_ = 0;
  ThreeRowSimplex lp_hi_, lp_lo_;
  CoverProver prover_;  // the node coverings' relaxation LP (warm between nodes)
  double last_excess_[2] = {0.0, 0.0};  // the last node root's distance beyond its point value, per side, rad/m
  // The affine levels' LPs, one per cell end and side: each starts warm from
  // the same end's and side's previous level, the closest problem solved
  // (one shared LP alternated between the ends' frames: ~10% more time).
  ThreeRowSimplex affine_lp_[2][2];
  // Kept so that their arrays (a dozen per point) are allocated once per task,
  // not per node and cell: prepare() rewrites every element it reads.
  NodeProblem node_problem_, end_problem_[2];
};

}  // namespace

NodeRelaxationValue node_relaxation(const mechanics::SupportSet& set, double rho, double dminus, double dplus,
                                    double range_lo, double range_hi, BoundSide side, double w, bool cor) {
  const FrameProblem fp = make_frame_problem(set, rho);
  NodeProblem prob;
  prob.prepare(set, fp, dminus, dplus, region_reach(set.cor_region, set.contact));
  prob.set_range(range_lo, range_hi);
  ThreeRowSimplex lp;
  const RootEval e = prob.evaluate(lp, side, w, cor);
  NodeRelaxationValue out{e.ok, e.value, e.derivative, 0.0};
  if (e.ok)
    for (int k = 0; k < kCorColumns; ++k) out.cor_mass += lp.value(fp.size() + k);
  return out;
}

std::vector<double> refine_for_sine_cells(const mechanics::SupportSet& set, const std::vector<double>& rho) {
  if (rho.size() < 2) return rho;
  // The conditions of sine_cell: (2/d) S r_max < kSineCellMaxSpeed and d / (2 S) > R_cor,
  // in unscaled units (both are scale-free ratios).
  const double d = (set.cop - set.contact).norm();
  double rmax = 0.0;
  for (const Vec2& p : set.points) rmax = std::max(rmax, (p - set.contact).norm());
  const double R_cor = region_reach(set.cor_region, set.contact);
  const double s_max = kSineRefineShare * std::min(kSineCellMaxSpeed * d / (2.0 * std::max(rmax, 1e-300)),
                                                   d / (2.0 * std::max(R_cor, 1e-300)));
  std::vector<double> out;
  for (size_t c = 0; c + 1 < rho.size(); ++c) {
    out.push_back(rho[c]);
    const double a = rho[c], b = rho[c + 1];
    const bool za = std::abs(std::sin(a)) <= kSineCellThreshold, zb = std::abs(std::sin(b)) <= kSineCellThreshold;
    if (za == zb) continue;  // no zero at exactly one end: nothing to refine
    const double z = za ? a : b, dir = za ? 1.0 : -1.0;
    std::vector<double> extra;
    double w = b - a;
    for (int k = 0; k < kMaxSineRefinements && !(std::abs(std::sin(w)) < s_max); ++k) {
      w *= 0.5;
      extra.push_back(z + dir * w);
    }
    if (za) std::reverse(extra.begin(), extra.end());  // increasing order
    out.insert(out.end(), extra.begin(), extra.end());
  }
  out.push_back(rho.back());
  return out;
}

double CellBound::at(double rho) const { return constant + sine * std::sin(rho); }

CellCertificate certify_cells(const mechanics::SupportSet& set, const std::vector<double>& rho,
                              const CellOptions& options, const NodeValues* nodes) {
  if (rho.size() < 2) throw std::invalid_argument("certify_cells: need at least two rho nodes");
  for (size_t c = 0; c + 1 < rho.size(); ++c)
    if (!(rho[c + 1] > rho[c]) || !(rho[c + 1] - rho[c] < 0.5 * kPi))
      throw std::invalid_argument("certify_cells: rho must increase with spacing below pi/2");
  if (nodes && (nodes->omega_lo.size() != rho.size() || nodes->omega_hi.size() != rho.size() ||
                nodes->status.size() != rho.size()))
    throw std::invalid_argument("certify_cells: node values do not match the grid");
  if (options.levels_per_lift < 1 || options.levels_per_lift > 64)
    throw std::invalid_argument("certify_cells: levels_per_lift = " + std::to_string(options.levels_per_lift) +
                                ": must be in [1, 64]");
  Certifier cert(set, rho, options, nodes);
  return cert.run_adaptive();
}

}  // namespace pullbounds::solve
