#pragma once
// The cell solver's lifted node problem (cells/cell_solver.h has the
// mathematics): one side at one node, its pieces between COR breakpoints,
// its evaluations and its interval relaxation for the covering proof.
// Internal to lib/core/cells.

#include "pullbounds/bound_side.h"
#include "geometry/outward_rounding.h"
#include "cells/cell_detail.h"
#include "mechanics/moment.h"
#include "mechanics/moment_curvature.h"
#include "mechanics/support_set.h"
#include "solve/frame_problem.h"
#include "solve/monotone_root.h"
#include "solve/omega_cover.h"
#include "lp/three_row_simplex.h"
#include "lp/weak_dual_bound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace pullbounds::solve::cells_detail {

// The lifted moments of NodeProblem::evaluate (the cell solver's hot loop),
// one clone per vector width like the fast solver's moment pass; the same
// IEEE operations per point in every clone (no FMA in this file).
void lifted_moment_pass(const double* __restrict x1, const double* __restrict x2, const double* __restrict lift,
                        const double* __restrict floor_radius, int n, double w, double sign, double up, double roundoff,
                        double* __restrict cost, double* __restrict dcost);

// The COR segments of an omega range (NodeProblem::set_range) and one
// side's cell width.
struct LiftSegments {
  bool has_pos, has_neg;
  double pos0, pos1, neg0, neg1;  // x_r in [pos0, pos1] and in [neg0, neg1]
  double width;
};

// One side's lifts (NodeProblem::set_range): per point, the distance D from
// its arc's box to the COR segments, rounded down (as
// mechanics::box_to_axis_segment_below); where D < zeroth_distance the point
// takes |g| <= r (floor_radius = r), else lift = max(lift, M2(r, D) w^2 / 8)
// (mechanics::moment_curvature_bound). `first`: lift and floor_radius are
// written (as if they held 0 and -inf before), else raised. Branch-free, one
// clone per vector width, the same IEEE operations in each.
void lift_pass(const double* __restrict xlo, const double* __restrict xhi, const double* __restrict ylo,
               const double* __restrict yhi, const double* __restrict zeroth_distance,
               const double* __restrict radius, int n, const LiftSegments& seg, bool first, double* __restrict lift,
               double* __restrict floor_radius);

struct Piece {
  double lo, hi;  // scaled omega
  bool cor;       // COR columns included on this piece
};

// Lifted node problem: one side (upper: max, lower: min) at one node.
class NodeProblem {
 public:
  using Side = pullbounds::BoundSide;  // pullbounds/bound_side.h

  // Per node: the points' radii and the bounding boxes of their arcs over the
  // two cells next to the node (independent of the omega range), and the columns.
  void prepare(const mechanics::SupportSet& set, const FrameProblem& fp, double dminus, double dplus,
               double R_cor) {
    fp_ = &fp;
    set_ = &set;
    const int n = fp.size();
    lift_.assign(static_cast<size_t>(n), 0.0);
    radius_.assign(static_cast<size_t>(n), 0.0);
    floor_radius_.assign(static_cast<size_t>(n), 0.0);
    for (ArcSide& a : arcs_) a.resize(static_cast<size_t>(n));
    dminus_ = dminus;
    dplus_ = dplus;
    range_lo_ = kInf;  // no lifts for this node yet
    range_hi_ = -kInf;
    // The arcs over [theta - d-, theta] and [theta, theta + d+] by turning
    // each point (mechanics::turned_arc_box: no trigonometry per point).
    const double cm = std::cos(dminus), sm = std::sin(dminus), cp = std::cos(dplus), sp = std::sin(dplus);
    for (int i = 0; i < n; ++i) {
      const double x = fp.x1[i], y = fp.x2[i];
      const double r = mechanics::norm_up(x, y);  // an upper bound: lifts and |g| <= r stay valid
      radius_[i] = r;
      if (dminus > 0) arcs_[0].set(i, mechanics::turned_arc_box(x, y, cm, sm, false, r), r, dminus);
      if (dplus > 0) arcs_[1].set(i, mechanics::turned_arc_box(x, y, cp, sp, true, r), r, dplus);
    }
    const size_t cols = static_cast<size_t>(n + kCoverColumns);
    x_.assign(cols, 0.0);
    y_.assign(cols, 0.0);
    cap_.assign(cols, set.mass_cap);
    cost_.assign(cols, 0.0);
    dcost_.assign(cols, 0.0);
    std::copy(fp.x1.begin(), fp.x1.end(), x_.begin());
    std::copy(fp.x2.begin(), fp.x2.end(), y_.begin());
    const double reach = std::max(dminus, dplus);
    cop_range_ = std::isfinite(set.mass_cap) ? std::min(1.0, 2.0 * set.mass_cap) * R_cor / fp.scale * reach : 0.0;
  }

  // The lifts, valid for omega in [range_lo, range_hi] (scaled) and rho in the node's two cells.
  void set_range(double range_lo, double range_hi) {
    range_lo_ = range_lo;
    range_hi_ = range_hi;
    const int n = fp_->size();
    // COR segments on the frame's x-axis over the omega range (scaled):
    // omega in [lo, min(hi, 0)) puts x_r = -1/omega in [pos0, pos1], omega in
    // (max(lo, 0), hi] puts it in [neg0, neg1].
    const bool has_pos = range_lo < 0, has_neg = range_hi > 0;
    const double pos0 = has_pos ? 1.0 / -range_lo : kInf;
    const double pos1 = has_pos ? (range_hi < 0 ? 1.0 / -range_hi : kInf) : kInf;
    const double neg1 = has_neg ? -1.0 / range_hi : -kInf;
    const double neg0 = has_neg ? (range_lo > 0 ? -1.0 / range_lo : -kInf) : -kInf;
    // The first side's pass writes the lifts, a second one raises them.
    bool first = true;
    for (int side = 0; side < 2; ++side) {
      const double w = side == 0 ? dminus_ : dplus_;
      if (!(w > 0)) continue;
      const ArcSide& a = arcs_[side];
      const LiftSegments seg{has_pos, has_neg, pos0, pos1, neg0, neg1, w};
      lift_pass(a.xlo.data(), a.xhi.data(), a.ylo.data(), a.yhi.data(), a.zeroth_distance.data(), radius_.data(), n,
                seg, first, lift_.data(), floor_radius_.data());
      first = false;
    }
    if (first) {  // no cell next to the node: no lift
      std::fill(lift_.begin(), lift_.end(), 0.0);
      std::fill(floor_radius_.begin(), floor_radius_.end(), -kInf);
    }
  }

  // Whether the current lifts were computed for a range containing [a, b] (scaled).
  bool lifts_cover(double a, double b) const { return a >= range_lo_ && b <= range_hi_; }

  RootEval evaluate(ThreeRowSimplex& lp, Side side, double w, bool cor) {
    const FrameProblem& fp = *fp_;
    const int n = fp.size();
    const double sign = side == Side::Lower ? 1.0 : -1.0;  // minimise sign * G
    // Upper: G = max(r, g + lift) where the zeroth-order bound serves, else
    // g + lift; lower: G = min(-r, g - lift), else g - lift; then the roundoff
    // allowance. Branch-free so that it vectorises (see mechanics::moment).
    const double* x1 = fp.x1.data();
    const double* x2 = fp.x2.data();
    const double* lift = lift_.data();
    const double* floor_radius = floor_radius_.data();  // r where the zeroth-order bound serves, else -inf
    double* cost = cost_.data();
    double* dcost = dcost_.data();
    const bool upper = side == Side::Upper;
    const double up = upper ? 1.0 : -1.0;
    const double roundoff = upper ? kCellRoundoff : -kCellRoundoff;
    lifted_moment_pass(x1, x2, lift, floor_radius, n, w, sign, up, roundoff, cost, dcost);
    double range = 0.0;
    for (int k = 0; k < kCorColumns; ++k) cap_[n + k] = 0.0;
    // The COR columns sit at R u_k (fixed directions u_k, R = |x_r| = 1/|w|)
    // with costs sign (+-R + roundoff): by the envelope theorem they add
    // sum_k p_k (dc_k/dw - pi . da_k/dw), da_k/dw = (0, x_k, y_k) R'/R. Left
    // out, Newton's steps were ~2.4 times too long wherever the optimum
    // holds COR mass, and those searches fell back to bisection (~30
    // evaluations instead of ~4).
    double dR_over_R = 0.0;
    if (cor && w != 0.0) {
      const double xr = mechanics::rotation_centre(w);
      const double R = std::abs(xr);
      const double dR = -std::copysign(1.0, w) / (w * w);  // dR/dw
      dR_over_R = dR / R;
      const double theta0 = xr > 0 ? 0.0 : kPi;
      std::vector<Vec2> where;
      if (std::isfinite(set_->mass_cap)) {
        where.push_back(Vec2(xr, 0.0));
        range = cop_range_;
      } else {
        const double half = 0.5 * (dminus_ + dplus_);
        const double mid = theta0 + 0.5 * (dminus_ - dplus_);
        where.push_back(R * Vec2(std::cos(theta0 - dplus_), std::sin(theta0 - dplus_)));
        where.push_back(R * Vec2(std::cos(theta0 + dminus_), std::sin(theta0 + dminus_)));
        // Tangents at the two ends meet at radius R / cos(half) on the bisecting ray.
        where.push_back(R / std::cos(half) * Vec2(std::cos(mid), std::sin(mid)));
      }
      int k = 0;
      for (const Vec2& p : where) {
        for (double s : {-1.0, 1.0}) {
          x_[n + k] = p.x();
          y_[n + k] = p.y();
          cap_[n + k] = set_->mass_cap;
          cost_[n + k] = sign * (s * R + (side == Side::Upper ? kCellRoundoff : -kCellRoundoff));
          dcost_[n + k] = sign * s * dR;
          ++k;
        }
      }
    }
    ThreeRowSimplex::Columns cols{x_.data(), y_.data(), cap_.data(), n + kCorColumns, range, range};
    const auto status = lp.solve(cols, cost_.data(), Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2), dcost_.data());
    if (status == ThreeRowSimplex::Status::Infeasible) return {false, true, 0, 0};
    if (status != ThreeRowSimplex::Status::Optimal) return {false, false, 0, 0};
    double d = lp.second_dot();
    if (dR_over_R != 0.0) {
      const Eigen::Vector3d pi = lp.duals();
      for (int k = 0; k < kCorColumns; ++k)
        if (cap_[n + k] > 0.0) d -= lp.value(n + k) * dR_over_R * (pi[1] * x_[n + k] + pi[2] * y_[n + k]);
    }
    return {true, false, sign * lp.objective(), sign * d};
  }

  // The interval relaxation on the scaled omega interval [a, b] (one side of
  // 0) in the min form of omega_cover.h: its exact optimum is <= sign G-form
  // of evaluate() at every omega of [a, b] (sign = +1 lower, -1 upper), for
  // the lift range set by set_range. Why: each lifted cost is non-increasing
  // in omega (g_i + lift, max(r_i, g_i + lift), min(-r_i, g_i - lift): the
  // lifts are constants), so the costs at the inner end (b for lower, a for
  // upper) bound them on the interval; the COR columns sit at R u_k with
  // moments +-R + roundoff, R = 1/|omega|: uncapped, both position and
  // moment are linear in R, so the columns at R(a) and R(b) span every R
  // between (twelve columns); capped, the two at the node's axis point of
  // the inner end with moments -R_max and +R_min, both CoP rows widened by
  // what the COR mass (<= min(1, 2U)) can move radially, |R(a) - R(b)|.
  // False when an end is 0 with the COR columns in (R unbounded).
  // node_only (uncapped classes): the COR columns along the node's own axis
  // direction only (four columns: R(a), R(b), moments +-R), for the affine
  // levels' interpolation of the COR (cell_solver.h); its optimum then holds
  // at rho_j alone, not over the node's cells.
  bool relaxation(Side side, double a, double b, bool cor, CoverProblem::Relaxation& out, bool node_only = false) {
    const FrameProblem& fp = *fp_;
    const int n = fp.size();
    const bool upper = side == Side::Upper;
    const double sign = upper ? -1.0 : 1.0;
    const double inner = upper ? a : b;
    lifted_moment_pass(fp.x1.data(), fp.x2.data(), lift_.data(), floor_radius_.data(), n, inner, sign,
                       upper ? 1.0 : -1.0, upper ? kCellRoundoff : -kCellRoundoff, cost_.data(), dcost_.data());
    for (int k = 0; k < kCoverColumns; ++k) cap_[n + k] = 0.0;
    double range = 0.0;  // as in evaluate(): the CoP rows are ranged only with the COR columns in
    if (cor) {
      if (a == 0.0 || b == 0.0) return false;
      const double Ra = 1.0 / std::abs(a), Rb = 1.0 / std::abs(b);
      const double theta0 = inner < 0 ? 0.0 : kPi;  // x_r = -1/omega > 0 for omega < 0
      int k = n;
      auto column = [&](const Vec2& p, double c) {
        x_[k] = p.x();
        y_[k] = p.y();
        cap_[k] = set_->mass_cap;
        cost_[k] = c;
        ++k;
      };
      const double rnd = upper ? kCellRoundoff : -kCellRoundoff;
      if (std::isfinite(set_->mass_cap)) {
        const double R = 1.0 / std::abs(inner), Rmax = std::max(Ra, Rb), Rmin = std::min(Ra, Rb);
        const Vec2 at(theta0 == 0.0 ? R : -R, 0.0);
        column(at, -Rmax - kCellRoundoff);
        column(at, Rmin - kCellRoundoff);
        range = cop_range_ + geometry::up(std::min(1.0, 2.0 * set_->mass_cap) * std::abs(Ra - Rb), geometry::kFewOps);
      } else {
        const double half = 0.5 * (dminus_ + dplus_);
        const double mid = theta0 + 0.5 * (dminus_ - dplus_);
        const Vec2 dirs[3] = {Vec2(std::cos(theta0 - dplus_), std::sin(theta0 - dplus_)),
                              Vec2(std::cos(theta0 + dminus_), std::sin(theta0 + dminus_)),
                              Vec2(std::cos(mid), std::sin(mid)) / std::cos(half)};
        const Vec2 axis[1] = {Vec2(theta0 == 0.0 ? 1.0 : -1.0, 0.0)};
        const Vec2* const use = node_only ? axis : dirs;
        const int count = node_only ? 1 : 3;
        for (double R : {Ra, Rb})
          for (int d = 0; d < count; ++d)
            for (double s : {-1.0, 1.0}) column(R * use[d], sign * (s * R + rnd));
      }
    }
    out.columns = ThreeRowSimplex::Columns{x_.data(), y_.data(), cap_.data(), n + kCoverColumns, range, range};
    out.cost = cost_.data();
    out.rhs = Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2);
    return true;
  }

 private:
  const FrameProblem* fp_ = nullptr;
  const mechanics::SupportSet* set_ = nullptr;
  // One side's arcs (0: the cell before the node, 1: after), by coordinate
  // so that lift_pass vectorises, and the zeroth-order threshold per point.
  struct ArcSide {
    std::vector<double> xlo, xhi, ylo, yhi, zeroth_distance;
    void resize(size_t n) {
      for (auto* v : {&xlo, &xhi, &ylo, &yhi, &zeroth_distance}) v->assign(n, 0.0);
    }
    void set(int i, const mechanics::Box& b, double r, double w) {
      xlo[i] = b.xlo;
      xhi[i] = b.xhi;
      ylo[i] = b.ylo;
      yhi[i] = b.yhi;
      zeroth_distance[i] = mechanics::zeroth_order_distance(r, w);
    }
  };
  std::vector<double> lift_, radius_, floor_radius_;
  ArcSide arcs_[2];
  double dminus_ = 0, dplus_ = 0, cop_range_ = 0;
  double range_lo_ = kInf, range_hi_ = -kInf;  // set_range's last range (none yet: covers nothing)
  std::vector<double> x_, y_, cap_, cost_, dcost_;
};

// The covering's view of one side of a node problem (omega_cover.h): the
// relaxation and evaluations of NodeProblem on its pieces. The COR columns
// are in wherever a piece that has them touches the interval.
class NodeCover final : public CoverProblem {
 public:
  NodeCover(NodeProblem& prob, NodeProblem::Side side, const std::vector<Piece>& pieces, ThreeRowSimplex& lp)
      : prob_(prob), side_(side), pieces_(pieces), lp_(lp) {}
  bool relaxation(RootEnd, double a, double b, Relaxation& out) override {
    return prob_.relaxation(side_, a, b, cor_may_be_inside(a, b), out);
  }
  RootEval evaluate(RootEnd, double w) override { return prob_.evaluate(lp_, side_, w, cor_may_be_inside(w, w)); }
  bool cor_may_be_inside(double a, double b) const override {
    const double m = kPieceMargin * std::max(std::abs(a), std::abs(b));
    for (const Piece& p : pieces_)
      if (p.cor && p.lo <= b + m && p.hi >= a - m) return true;
    return false;
  }
  std::vector<double> jumps() const {
    std::vector<double> out;
    for (size_t k = 1; k < pieces_.size(); ++k) out.push_back(pieces_[k].lo);
    return out;
  }

 private:
  NodeProblem& prob_;
  NodeProblem::Side side_;
  const std::vector<Piece>& pieces_;
  ThreeRowSimplex& lp_;
};

}  // namespace pullbounds::solve::cells_detail
