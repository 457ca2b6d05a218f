#include "cells/cell_solver.h"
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

constexpr double kInf = std::numeric_limits<double>::infinity();
// Round-off allowance added to every lifted moment (scaled units, ~1 m / L).
constexpr double kCellRoundoff = 1e-12;
// A cell whose closure comes this close (in |sin rho|) to a zero of sin is a sine cell.
constexpr double kSineCellThreshold = 1e-9;
// Sine cells need (2/d) S r_max below this (monotone relaxed moments, docs/theory.md §9 note in the header).
constexpr double kSineCellMaxSpeed = 0.5;
// Lift passes per node end, and the shrink of the omega range that earns another pass.
constexpr int kLiftPasses = 4;
constexpr double kLiftPassShrink = 0.5;
// Refinement target: this share of the largest |sin| the sine-cell conditions allow.
constexpr double kSineRefineShare = 0.9;
// First Newton iterate of a node root: this share of the piece inside its inner end.
constexpr double kGuessShare = 1e-6;
// Number of COR columns reserved: two moments (+-|x_r|) at up to three positions.
constexpr int kCorColumns = 6;
// The interval relaxation's COR columns (NodeProblem::relaxation): those of
// both ends of the omega interval.
constexpr int kCoverColumns = 2 * kCorColumns;
// Angles (rad) within this of an arc's ends count as on the arc (CorArc).
constexpr double kArcAngleSlack = 1e-12;
// A piece counts as touching an omega interval within this share of |omega|
// (the pieces' ends are rounded; the covering includes the COR columns then).
constexpr double kPieceMargin = 1e-12;

using geometry::Vec2;

using mechanics::sin_range;

// Angle difference wrapped to (-pi, pi].
double wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a;
}

// The COR arc of node j at radius R on side theta0 (0: x_r > 0, pi: x_r < 0):
// frame-j angles theta0 + [-dplus, dminus] (see the header).
// Closed, with the rounding of an angle allowed: where the COR travels on an
// outline edge through the contact (the frame's x-axis along the edge), the
// circle meets that edge at angle 0 up to rounding, and a cell next to that
// node must see it (the point model's region is closed too, FrameProblem).
struct CorArc {
  double theta0, dminus, dplus;
  bool contains_angle(double phi) const {
    const double t = wrap(phi - theta0);
    return t >= -dplus - kArcAngleSlack && t <= dminus + kArcAngleSlack;
  }
};

// Region polygons in frame-j coordinates (unscaled).
using FramePolygons = std::vector<std::vector<Vec2>>;

FramePolygons region_in_frame(const geometry::Region& region, const mechanics::ContactFrame& frame) {
  FramePolygons out;
  for (const auto& poly : region) {
    std::vector<Vec2> v;
    for (const Vec2& p : poly.vertices) v.push_back(frame.to_frame(p));
    out.push_back(std::move(v));
  }
  return out;
}

// Whether the arc of radius R meets the region (frame-j polygons; `frame` maps back to body).
bool arc_meets_region(const FramePolygons& polys, const geometry::Region& region,
                      const mechanics::ContactFrame& frame, const CorArc& arc, double R) {
  // The closed region (FrameProblem::cor_inside): an arc end on the outline meets it.
  for (double t : {arc.theta0 - arc.dplus, arc.theta0 + arc.dminus})
    if (geometry::on_or_inside(region, frame.to_body(Vec2(R * std::cos(t), R * std::sin(t))), kCorBoundaryShare * R))
      return true;
  for (const auto& v : polys) {
    for (size_t i = 0, n = v.size(); i < n; ++i) {
      const Vec2 p = v[i], q = v[(i + 1) % n];
      const Vec2 e = q - p;
      // |p + t e|^2 = R^2: a t^2 + 2 b t + c = 0.
      const double a = e.squaredNorm(), b = p.dot(e), c = p.squaredNorm() - R * R;
      if (!(a > 0)) continue;
      const double disc = b * b - a * c;
      if (disc < 0) continue;
      const double sq = std::sqrt(disc);
      for (double t : {(-b - sq) / a, (-b + sq) / a}) {
        if (t < 0 || t > 1) continue;
        const Vec2 x = p + t * e;
        if (arc.contains_angle(std::atan2(x.y(), x.x()))) return true;
      }
    }
  }
  return false;
}

// Radii at which arc ∩ region can change: arc ends crossing edges, vertices
// inside the angle range, edge tangencies inside the angle range.
std::vector<double> arc_event_radii(const FramePolygons& polys, const CorArc& arc) {
  std::vector<double> radii;
  for (const auto& v : polys) {
    for (size_t i = 0, n = v.size(); i < n; ++i) {
      const Vec2 p = v[i], q = v[(i + 1) % n];
      if (arc.contains_angle(std::atan2(p.y(), p.x()))) radii.push_back(p.norm());
      const Vec2 e = q - p;
      const double ee = e.squaredNorm();
      if (ee > 0) {
        const double t = -p.dot(e) / ee;
        if (t > 0 && t < 1) {
          const Vec2 f = p + t * e;
          if (arc.contains_angle(std::atan2(f.y(), f.x()))) radii.push_back(f.norm());
        }
      }
      for (double ang : {arc.theta0 - arc.dplus, arc.theta0 + arc.dminus}) {
        const Vec2 u(std::cos(ang), std::sin(ang));
        // p + s e = R u  =>  cross(u, p) + s cross(u, e) = 0.
        const double cue = u.x() * e.y() - u.y() * e.x();
        if (cue == 0) continue;
        const double s = -(u.x() * p.y() - u.y() * p.x()) / cue;
        if (s < 0 || s > 1) continue;
        const double R = (p + s * e).dot(u);
        if (R > 0) radii.push_back(R);
      }
    }
  }
  return radii;
}

// The lifted moments of NodeProblem::evaluate (the cell solver's hot loop),
// one clone per vector width like the fast solver's moment pass; the same
// IEEE operations per point in every clone (no FMA in this file).
__attribute__((target_clones("avx512f", "avx2", "default")))
void lifted_moment_pass(const double* __restrict x1, const double* __restrict x2, const double* __restrict lift,
                        const double* __restrict floor_radius, int n, double w, double sign, double up, double roundoff,
                        double* __restrict cost, double* __restrict dcost) {
  for (int j = 0; j < n; ++j) {
    const mechanics::MomentValue m = mechanics::moment(x1[j], x2[j], w);
    const double g = m.g, dg = m.dg;
    const double shifted = g + up * lift[j];     // g + lift, or g - lift (up * lift is exact)
    const double floor = up * floor_radius[j];   // r, or -r (when used)
    // upper: shifted < r; lower: shifted > -r, i.e. -shifted < r (negation is exact).
    const bool use_floor = up * shifted < floor_radius[j];
    const double G = (use_floor ? floor : shifted) + roundoff;
    cost[j] = sign * G;
    dcost[j] = sign * (use_floor ? 0.0 : dg);
  }
}

struct Piece {
  double lo, hi;  // scaled omega
  bool cor;       // COR columns included on this piece
};

// Lifted node problem: one side (upper: max, lower: min) at one node.
class NodeProblem {
 public:
  enum class Side { Upper, Lower };

  // Per node: the points' radii and the bounding boxes of their arcs over the
  // two cells next to the node (independent of the omega range), and the columns.
  void prepare(const mechanics::SupportSet& set, const FrameProblem& fp, double dminus, double dplus,
               double R_cor) {
    fp_ = &fp;
    set_ = &set;
    const int n = fp.size();
    lift_.assign(static_cast<size_t>(n), 0.0);
    zeroth_.assign(static_cast<size_t>(n), 0);
    radius_.assign(static_cast<size_t>(n), 0.0);
    floor_radius_.assign(static_cast<size_t>(n), 0.0);
    boxes_.assign(2 * static_cast<size_t>(n), mechanics::Box{0, 0, 0, 0});
    zeroth_distance_.assign(2 * static_cast<size_t>(n), 0.0);
    dminus_ = dminus;
    dplus_ = dplus;
    for (int i = 0; i < n; ++i) {
      const double x = fp.x1[i], y = fp.x2[i];
      const double r = std::hypot(x, y);
      radius_[i] = r;
      if (!(r > 0)) continue;
      const double t = std::atan2(y, x);
      if (dminus > 0) boxes_[2 * i] = mechanics::arc_box(r, t - dminus, t);
      if (dplus > 0) boxes_[2 * i + 1] = mechanics::arc_box(r, t, t + dplus);
      // set_range's threshold per side (it depends on r and the cell width only).
      if (dminus > 0) zeroth_distance_[2 * i] = mechanics::zeroth_order_distance(r, dminus);
      if (dplus > 0) zeroth_distance_[2 * i + 1] = mechanics::zeroth_order_distance(r, dplus);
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
    const int n = fp_->size();
    // COR segments on the frame's x-axis over the omega range (scaled):
    // omega in [lo, min(hi, 0)) puts x_r = -1/omega in [pos0, pos1], omega in
    // (max(lo, 0), hi] puts it in [neg0, neg1].
    const bool has_pos = range_lo < 0, has_neg = range_hi > 0;
    const double pos0 = has_pos ? 1.0 / -range_lo : kInf;
    const double pos1 = has_pos ? (range_hi < 0 ? 1.0 / -range_hi : kInf) : kInf;
    const double neg1 = has_neg ? -1.0 / range_hi : -kInf;
    const double neg0 = has_neg ? (range_lo > 0 ? -1.0 / range_lo : -kInf) : -kInf;
    for (int i = 0; i < n; ++i) {
      const double r = radius_[i];
      if (!(r > 0)) continue;
      double lift = 0.0;
      bool zeroth = false;
      for (int side = 0; side < 2; ++side) {
        const double w = side == 0 ? dminus_ : dplus_;
        if (!(w > 0)) continue;
        const mechanics::Box& box = boxes_[2 * i + side];
        double D = kInf;
        if (has_pos) D = std::min(D, mechanics::box_to_axis_segment(box, pos0, pos1));
        if (has_neg) D = std::min(D, mechanics::box_to_axis_segment(box, neg0, neg1));
        // Cell-local choice (see the header): this cell uses |g| <= r when the
        // COR comes within the distance at which the lift would reach r.
        if (D < zeroth_distance_[2 * i + side])  // mechanics::zeroth_order_distance(r, w)
          zeroth = true;
        else
          lift = std::max(lift, mechanics::moment_curvature_bound(r, D) * w * w / 8.0);
      }
      zeroth_[i] = zeroth ? 1 : 0;
      floor_radius_[i] = zeroth ? radius_[i] : -std::numeric_limits<double>::infinity();
      lift_[i] = lift;  // the largest lift of the second-order cells next to the node
    }
  }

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
  bool relaxation(Side side, double a, double b, bool cor, CoverProblem::Relaxation& out) {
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
        range = cop_range_ + std::min(1.0, 2.0 * set_->mass_cap) * std::abs(Ra - Rb) * (1.0 + 1e-15);
      } else {
        const double half = 0.5 * (dminus_ + dplus_);
        const double mid = theta0 + 0.5 * (dminus_ - dplus_);
        const Vec2 dirs[3] = {Vec2(std::cos(theta0 - dplus_), std::sin(theta0 - dplus_)),
                              Vec2(std::cos(theta0 + dminus_), std::sin(theta0 + dminus_)),
                              Vec2(std::cos(mid), std::sin(mid)) / std::cos(half)};
        for (double R : {Ra, Rb})
          for (const Vec2& u : dirs)
            for (double s : {-1.0, 1.0}) column(R * u, sign * (s * R + rnd));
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
  std::vector<double> lift_, radius_, floor_radius_;
  std::vector<mechanics::Box> boxes_;  // per point: arcs over the left and right cells
  std::vector<double> zeroth_distance_;  // per point and side: mechanics::zeroth_order_distance(r, cell width)
  std::vector<char> zeroth_;
  double dminus_ = 0, dplus_ = 0, cop_range_ = 0;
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

// The tightest line y = q0 + q1 sin(rho) (smallest value at the cell's
// midpoint, not above `cap` at either end) above the staircase that the
// levels prove on the cell [ra, rb].
// With t = (rho - ra) / (rb - ra) and the levels ascending: level k proves
// y(rho_t) <= y_k wherever (1 - t) A_k + t B_k < 0 (A_k, B_k the
// sign-oriented lifted end values at y_k, with lifts for [y_k, y_k+1] only)
// AND every level above it holds at t (the chain: together they cover
// [y_k, ymax]); ymax holds everywhere. Each level's t-set is an interval
// (linear condition, intersected with the next level's), shrunk by
// kAffineShrink so that round-off in its end cannot enlarge it; the staircase is constant between the sets' ends, and since sin
// is monotone on the cell (the caller checks), a line that is above each
// step's value at both ends of the step is above it on the whole step.
struct AffineBound {
  bool ok = false;
  double q0 = 0.0, q1 = 0.0;
};

constexpr double kAffineShrink = 1e-9;

AffineBound affine_majorant(double ra, double rb, const std::vector<double>& y, const std::vector<double>& A,
                            const std::vector<double>& B, double ymax, double cap) {
  struct Range {
    double lo, hi;  // closed; empty when lo > hi
  };
  const size_t n = y.size();
  std::vector<Range> sets(n);
  std::vector<double> cuts{0.0, 1.0};
  for (size_t k = 0; k < n; ++k) {
    const double a = A[k], b = B[k];
    Range r{2.0, -1.0};
    if (a < 0.0 && b < 0.0) {
      r = {0.0, 1.0};
    } else if (a >= 0.0 && b < 0.0) {
      r = {a / (a - b) + kAffineShrink, 1.0};  // t > a / (a - b); a - b >= |a|: no cancellation
    } else if (a < 0.0 && b >= 0.0) {
      r = {0.0, -a / (b - a) - kAffineShrink};  // t < -a / (b - a)
    }
    sets[k] = r;
  }
  // Chain (levels ascending): a level holds where every level above it holds.
  for (size_t k = n; k-- > 1;) {
    sets[k - 1].lo = std::max(sets[k - 1].lo, sets[k].lo);
    sets[k - 1].hi = std::min(sets[k - 1].hi, sets[k].hi);
  }
  for (size_t k = 0; k < n; ++k)
    for (double t : {sets[k].lo, sets[k].hi})
      if (t > 0.0 && t < 1.0) cuts.push_back(t);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<double> u, v;  // constraint points: sin(rho) and the staircase value there
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double tl = cuts[i], tr = cuts[i + 1], mid = 0.5 * (tl + tr);
    double val = ymax;
    for (size_t k = 0; k < n; ++k)
      if (sets[k].lo <= mid && mid <= sets[k].hi) val = std::min(val, y[k]);
    for (double t : {tl, tr}) {
      u.push_back(std::sin(ra + t * (rb - ra)));
      v.push_back(val);
    }
  }
  const double um = std::sin(0.5 * (ra + rb)), u0 = std::sin(ra), u1 = std::sin(rb);
  AffineBound best{true, ymax, 0.0};  // the constant is always feasible
  double best_obj = ymax;
  for (size_t i = 0; i < u.size(); ++i)
    for (size_t j = i + 1; j < u.size(); ++j) {
      if (!(std::abs(u[j] - u[i]) > 1e-12 * (rb - ra))) continue;
      const double q1 = (v[j] - v[i]) / (u[j] - u[i]), q0 = v[i] - q1 * u[i];
      double worst = 0.0;
      for (size_t m = 0; m < u.size(); ++m) worst = std::max(worst, v[m] - (q0 + q1 * u[m]));
      const double obj = q0 + worst + q1 * um;
      // Not above `cap` at either end (the caller's bound on how far above the constant).
      if (!(q0 + worst + q1 * u0 <= cap && q0 + worst + q1 * u1 <= cap)) continue;
      if (obj < best_obj) {
        best_obj = obj;
        best = {true, q0 + worst, q1};
      }
    }
  // Round-off in evaluating q0 + q1 sin(rho) anywhere on the cell.
  best.q0 += 1e-12 * (1.0 + std::abs(best.q0) + std::abs(best.q1));
  return best;
}

struct NodeRoot {
  BoundStatus status = BoundStatus::Ok;
  double hi = 0, lo = 0;  // unscaled rad/m
  std::string message;
};

// The outermost root over the pieces clipped to [lo, hi] (scan from the far
// end; see the header). No sign change in the range: the relaxed problem
// is infeasible on all of it, and the inner end (lo for Upper, hi for Lower)
// is returned, which is then a valid bound.
RootOutcome outermost_root(NodeProblem& prob, ThreeRowSimplex& lp, NodeProblem::Side side,
                           const std::vector<Piece>& all, double lo, double hi, const RootSearch& search,
                           int& evals) {
  RootOutcome out;
  const bool upper = side == NodeProblem::Side::Upper;
  std::vector<Piece> pieces;
  for (const Piece& p : all) {
    const Piece c{std::max(p.lo, lo), std::min(p.hi, hi), p.cor};
    if (c.hi > c.lo) pieces.push_back(c);
  }
  const size_t m = pieces.size();
  for (size_t step = 0; step < m; ++step) {
    const Piece& pc = pieces[upper ? m - 1 - step : step];
    auto eval = [&](double w) { return prob.evaluate(lp, side, w, pc.cor); };
    const RootEval inner = eval(upper ? pc.lo : pc.hi);
    ++evals;
    if (!inner.ok) {
      out.status = inner.infeasible ? BoundStatus::InfeasibleClass : BoundStatus::Failed;
      out.message = inner.infeasible ? "no distribution of the class has this CoP" : "LP failed in a cell";
      return out;
    }
    if (upper ? inner.value < 0 : inner.value > 0) continue;  // no sign change on this piece
    // The root is in this piece. Newton from just inside the inner end (the
    // relaxed root sits O(delta^2) beyond it), the outer end's sign confirmed
    // only if the bracket shrinks onto it (then it is the root).
    RootSearch s = search;
    s.clamp_to_bracket = true;
    const double span = pc.hi - pc.lo;
    const double guess = upper ? pc.lo + kGuessShare * span : pc.hi - kGuessShare * span;
    return find_monotone_root(eval, upper ? RootEnd::Upper : RootEnd::Lower, pc.lo, pc.hi, upper, !upper, guess, s,
                              evals);
  }
  out.root = upper ? lo : hi;
  return out;
}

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
  // solved again (node_cache_).
  CellCertificate run_adaptive() {
    std::vector<int> depth(rho_.size() - 1, 0);
    long evaluations = 0, covers = 0, cover_lps = 0, unproven = 0;
    for (;;) {
      CellCertificate out = run();
      evaluations += out.evaluations;
      covers += out.covers;
      cover_lps += out.cover_lps;
      unproven += out.unproven_covers;
      out.evaluations = 0;
      std::vector<char> split(out.cells.size(), 0);
      bool any = false;
      for (size_t c = 0; c < out.cells.size(); ++c) {
        const CellResult& cell = out.cells[c];
        if (cell.status != BoundStatus::Ok || cell.kind != CellKind::Constant ||
            depth[c] >= std::max(options_.max_refine_depth, options_.max_gross_depth))
          continue;
        const double hi = std::max(point_hi_[c], point_hi_[c + 1]), lo = std::min(point_lo_[c], point_lo_[c + 1]);
        const double excess = std::max(cell.upper.constant - hi, lo - cell.lower.constant);
        const double scale = std::max(std::abs(hi), std::abs(lo));
        const double tol = depth[c] < options_.max_refine_depth
                               ? options_.refine_tolerance + options_.refine_relative * scale
                               : options_.gross_excess + options_.gross_relative * scale;
        if (excess > tol) split[c] = any = true;
      }
      if (!any) {
        if (options_.affine_levels > 0) {
          for (size_t c = 0; c < out.cells.size(); ++c) affine_cell(c, out);
        }
        out.rho = rho_;
        out.evaluations += evaluations;
        out.covers = covers;
        out.cover_lps = cover_lps;
        out.unproven_covers = unproven;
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
        const double m = 0.5 * (rho_[c] + rho_[c + 1]);
        const BoundResult b = fast_.solve(set_, m);
        rho.push_back(m);
        lo.push_back(b.omega_lo);
        hi.push_back(b.omega_hi);
        st.push_back(b.status);
        dep.push_back(depth[c] + 1);
        dep.push_back(depth[c] + 1);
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
    const FrameProblem fp = make_frame_problem(set_, a);
    const double L = fp.scale, dh = d_ / L;
    const double S = std::max(std::abs(std::sin(a)), std::abs(std::sin(b)));
    const int n = fp.size();
    // The two conditions first: they fail on every cell away from the zeros
    // of sin (S large), and the arcs below cost an atan2 and two sincos per point.
    if (!(dh / (2.0 * S) > R_cor_ / L)) return false;  // the COR could enter the region
    const double numax = 2.0 / dh;  // |nu| <= 2 / d (scaled)
    std::vector<double> radius(static_cast<size_t>(n));
    double rmax = 0.0;
    for (int i = 0; i < n; ++i) rmax = std::max(rmax, radius[i] = std::hypot(fp.x1[i], fp.x2[i]));
    if (!(numax * S * rmax < kSineCellMaxSpeed)) return false;
    std::vector<double> A_hi(static_cast<size_t>(n)), A_lo(static_cast<size_t>(n)), B(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double x = fp.x1[i], y = fp.x2[i], rr = radius[i];
      const double t = std::atan2(y, x);
      const mechanics::Box box = mechanics::arc_box(rr, t, t + w);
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
  void affine_cell(size_t c, CellCertificate& out) {
    CellResult& r = out.cells[c];
    if (r.status != BoundStatus::Ok || is_sine_cell(c)) return;  // cells at 0 and pi keep vanishing there
    const double ra = rho_[c], rb = rho_[c + 1], w = rb - ra;
    if (!mechanics::sin_monotone(ra, rb)) return;
    const NodeRoot na = solve_node(c, out), nb = solve_node(c + 1, out);  // cached: the cell's own roots
    if (na.status != BoundStatus::Ok || nb.status != BoundStatus::Ok) return;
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
      const bool spike = options_.spike_levels > 0 && ymax - pmax > 4.0 * step && pmax < ymax;
      if (spike) {
        const int m = options_.spike_levels;
        const double top = std::min(ymin, pmax + 2.0 * step + (pmax - pmin));
        for (int k = 0; k <= m; ++k) level.push_back(pmin + (top - pmin) * k / m);
      }
      if (level.empty()) continue;
      std::sort(level.begin(), level.end());
      level.erase(std::unique(level.begin(), level.end()), level.end());
      if (!(level.back() < ymax)) continue;
      // Level k carries the lifts of its own omega interval [y_k, y_k+1]
      // (y_n = ymax), inside one COR piece at each end: on a COR-free piece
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
      std::vector<double> A(level.size()), B(level.size());
      bool ok = true;
      for (int k = 0; k < levels && ok; ++k) {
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
        for (int e = 0; e < 2 && ok && one_piece; ++e) {
          const double L = ends[e].fp.scale;
          ends[e].prob.set_range(from * L, to * L);
          ++out.evaluations;
          if (cor[e] && options_.cover) {
            // With the COR columns in, the end problem need not be monotone on
            // [from, to] (omega_cover.h): the value that bounds it there is
            // the interval relaxation's, from weak duality (min form V <=
            // sigma-oriented -value on the whole interval).
            double v = 0.0;
            ok = relaxed_bound(ends[e].prob, ps, from * L, to * L, v);
            value[e] = -v * L;
            continue;
          }
          const RootEval ev = ends[e].prob.evaluate(upper ? lp_hi_ : lp_lo_, ps, sigma * y0 * L, cor[e]);
          ok = ev.ok;
          value[e] = sigma * ev.value * L;  // scaled moments are metres / L
        }
        A[static_cast<size_t>(k)] = value[0];
        B[static_cast<size_t>(k)] = value[1];
      }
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
    if (!affine) return;
    // Kind: sine when a side still has the sine form (constant = 0), else affine.
    const bool sine_left = (r.upper.constant == 0.0 && r.upper.sine != 0.0) || (r.lower.constant == 0.0 && r.lower.sine != 0.0);
    r.kind = sine_left ? CellKind::Sine : CellKind::Affine;
  }

  // A proven lower bound v of the min-form interval relaxation of `prob` on
  // the scaled [a, b] (NodeProblem::relaxation, COR columns in): weak
  // duality with the duals of its LP. False when the LP fails.
  bool relaxed_bound(NodeProblem& prob, NodeProblem::Side side, double a, double b, double& v) {
    CoverProblem::Relaxation r;
    if (!prob.relaxation(side, a, b, true, r)) return false;
    if (affine_lp_.solve(r.columns, r.cost, r.rhs) != ThreeRowSimplex::Status::Optimal) return false;
    const WeakDualBound bound = weak_dual_bound(r.columns, r.cost, r.rhs, affine_lp_.duals());
    v = bound.value - bound.margin;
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
    for (int side = 0; side < 2; ++side) {
      const bool upper = side == 0;
      for (int pass = 0; pass < kLiftPasses; ++pass) {
        const double from = upper ? pt_hi : Lo, to = upper ? U : pt_lo;
        if (!(to > from)) break;
        prob.set_range(from, to);
        const RootOutcome r = outermost_root(prob, upper ? lp_hi_ : lp_lo_,
                                             upper ? NodeProblem::Side::Upper : NodeProblem::Side::Lower, pieces,
                                             from, to, search, evals);
        if (r.status != BoundStatus::Ok) {
          out.evaluations += evals;
          res.status = r.status;
          res.message = "cell node at rho = " + std::to_string(rj) + ": " + r.message;
          return res;
        }
        // Outermost, proven (omega_cover.h): the pieces are monotone only
        // where the COR columns carry no mass, so the range beyond the root
        // is covered; a covering that does not close gives the range's end.
        double root = r.root;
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
        const double before = to - from;
        (upper ? U : Lo) = root;
        const double after = upper ? U - pt_hi : pt_lo - Lo;
        if (!(after < kLiftPassShrink * before)) break;  // the range no longer shrinks much
      }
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
  std::vector<double> point_lo_, point_hi_;  // point solves at the nodes, rad/m
  std::vector<BoundStatus> point_status_;
  double d_ = 0, R_cor_ = 0;
  ThreeRowSimplex lp_hi_, lp_lo_;
  CoverProver prover_;  // the node coverings' relaxation LP (warm between nodes)
  ThreeRowSimplex affine_lp_;  // the affine levels' interval relaxations
  // Kept so that their arrays (a dozen per point) are allocated once per task,
  // not per node and cell: prepare() rewrites every element it reads.
  NodeProblem node_problem_, end_problem_[2];
};

}  // namespace

NodeRelaxationValue node_relaxation(const mechanics::SupportSet& set, double rho, double dminus, double dplus,
                                    double range_lo, double range_hi, bool upper, double w, bool cor) {
  const FrameProblem fp = make_frame_problem(set, rho);
  NodeProblem prob;
  prob.prepare(set, fp, dminus, dplus, region_reach(set.cor_region, set.contact));
  prob.set_range(range_lo, range_hi);
  ThreeRowSimplex lp;
  const RootEval e = prob.evaluate(lp, upper ? NodeProblem::Side::Upper : NodeProblem::Side::Lower, w, cor);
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
  Certifier cert(set, rho, options, nodes);
  return cert.run_adaptive();
}

}  // namespace pullbounds::solve
