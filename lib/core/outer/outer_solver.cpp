#include "outer/outer_solver.h"
#include "pullbounds/angles.h"

#include "geometry/polygon.h"
#include "outer/cell_moment.h"
#include "mechanics/moment_curvature.h"
#include "mechanics/sin_range.h"
#include "pullbounds_internal/option_rules.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds::solve {

namespace {
// Area of a leaf polygon, rounded up (a cap may only grow).
double polygon_area(const std::vector<mechanics::Vec2>& ring) {
  return std::abs(geometry::signed_area(geometry::Polygon{ring})) * (1.0 + 1e-12);
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHalfSqrt2 = 0.70710678118654757;  // rounded up
// Round-off allowance (scaled units, moments are O(1)): added to every
// first-order remainder and, times (1 + |lambda|_1), to every certificate.
constexpr double kOuterRoundoff = 1e-12;
// Dantzig-Wolfe stops when certificate - master value <= this (scaled
// moment, ~1e-9 of the object's size): the certificate stays valid, it is
// only that much above the relaxation's optimum (~1e-7 rad/m at the root).
constexpr double kFillGap = 1e-9;
// The knapsack's band (price()): every kPieceSample-th piece estimates the
// slopes where the taken mass passes kBandLow and kBandHigh (the fill needs
// mass 1); the pieces between are selected, the steeper taken whole.
constexpr size_t kPieceSample = 16;
constexpr double kBandLow = 0.8;
constexpr double kBandHigh = 1.25;
// Fills an end problem keeps for the next evaluation (capped_certificate).
constexpr size_t kPoolFills = 16;
// Far-field error of a unit-distance cell (4 above): H(1, 1) / 4 and M2(1, 1) / 8.
constexpr double kFarSpatial = (2.0 + mechanics::kTwoOverSqrt3) / 4.0;
constexpr double kFarRho = (1.0 + 3.0 + mechanics::kTwoOverSqrt3) / 8.0;
// Sine cells (6 in the header): an evaluation is valid when every leaf has
// 1 + 2 a_min >= this (the bound of I stays finite and the COR stays off the
// leaf along the whole path 0 -> omega); |nu| S r_max <= 0.45 guarantees it.
constexpr double kSineMinQ = 0.1;
constexpr double kSineSafeSpeed = 0.45;
// int_0^1 (1 + t e)^(-3/2) dt = 2 / (p (p + 1)), p = sqrt(1 + e), e > -1: the
// bound of I in 6 of the header (upper with e = 2 a_min, as |v|^2 >= 1 + 2 t
// omega x1; lower with e = 2 a_max + b_max, as |v|^2 <= 1 + t (2 omega x1 +
// omega^2 r^2) for t in [0, 1]).
double sine_integral(double e) {
  const double p = std::sqrt(1.0 + e);
  return 2.0 / (p * (p + 1.0));
}

using mechanics::norm_up;  // |(x, y)| rounded up (cell_moment.h)

// The box of the counter-clockwise arc of radius r from (xa, ya) to (xb, yb)
// (an angle below pi/2, so at most one half-axis is crossed): the ends, and
// +-r where a half-axis is crossed (y turns positive at x > 0: the +x
// half-axis, x turns negative at y > 0: +y, and so on). The same box as
// mechanics::arc_box without its trigonometry.
mechanics::Box arc_box_ends(double xa, double ya, double xb, double yb, double r) {
  mechanics::Box b{std::min(xa, xb), std::max(xa, xb), std::min(ya, yb), std::max(ya, yb)};
  if (ya < 0.0 && yb >= 0.0) b.xhi = r;
  if (xa > 0.0 && xb <= 0.0) b.yhi = r;
  if (ya > 0.0 && yb <= 0.0) b.xlo = -r;
  if (xa < 0.0 && xb >= 0.0) b.ylo = -r;
  return b;
}

// What the searches interpolate: the relaxation's optimum lies between the
// attained value (primal) and the certificate (value); with the rounds cut
// short (sign_only_) the midpoint is the better estimate, taken only where it
// keeps the sign (negative exactly when the certificate is: the proof).
double search_value(const OuterSolver::Certificate& c) {
  if (!std::isfinite(c.primal)) return c.value;
  const double mid = 0.5 * (c.primal + c.value);
  if (c.value < 0.0) return mid;  // primal <= value < 0
  return c.primal >= 0.0 ? mid : c.value;
}

// Illinois regula falsi between u (unproven) and p (proven) until they are
// within tol or `budget` more evaluations are spent; returns the proven side.
template <class F>
double illinois(F& f, double u, double fu, double p, double fp, double tol, int budget) {
  int side = 0;
  for (int used = 0; std::abs(p - u) > tol && used < budget; ++used) {
    double m = 0.5 * (u + p);
    if (std::isfinite(fu) && std::isfinite(fp) && fu > fp) {
      const double t = fu / (fu - fp);
      const double lo = 0.02, hi = 0.98;  // keep away from the ends: guaranteed shrinkage
      m = u + std::clamp(t, lo, hi) * (p - u);
    }
    const double fm = f(m);
    if (fm < 0.0) {
      p = m;
      fp = fm;
      if (side == 1) fu *= 0.5;
      side = 1;
    } else {
      u = m;
      fu = std::isfinite(fm) ? fm : std::numeric_limits<double>::quiet_NaN();
      if (side == -1) fp *= 0.5;
      side = -1;
    }
  }
  return p;
}
}  // namespace

std::vector<std::string> OuterOptions::validate() const {
  options::Rules r("OuterOptions");
  r.check(tolerance >= 1e-12 && tolerance <= 1.0, "tolerance", tolerance, "must be in [1e-12, 1] rad/m");
  r.check(max_evaluations >= 4 && max_evaluations <= 10000, "max_evaluations", max_evaluations, "must be in 4..10000");
  r.check(max_expansions >= 1 && max_expansions <= 200, "max_expansions", max_expansions, "must be in 1..200");
  r.check(max_refine_depth >= 0 && max_refine_depth <= 10, "max_refine_depth", max_refine_depth, "must be in 0..10");
  r.check(refine_share > 0.0 && refine_share <= 1e6, "refine_share", refine_share, "must be in (0, 1e6]");
  r.check(max_rounds >= 0 && max_rounds <= 100, "max_rounds", max_rounds, "must be in 0..100");
  return r.take();
}

OuterSolver::OuterSolver(const OuterOptions& options) : options_(options) {
  if (const auto broken = options.validate(); !broken.empty()) throw std::invalid_argument(options::joined(broken));
}

void OuterSolver::prepare(const mechanics::OuterSet& set, double rho_a, double rho_b) {
  if (!(rho_b >= rho_a) || !(rho_b - rho_a < 0.5 * kPi))
    throw std::invalid_argument("OuterSolver: need rho_a <= rho_b < rho_a + pi/2");
  if (set.size() == 0) throw std::invalid_argument("OuterSolver: the outer set has no cells");
  // The multipliers carry over between calls on the same set (neighbouring
  // rho have similar ones); they only choose where the search for a
  // certificate starts, so results stay deterministic for a given call order.
  if (set_ != &set)
    for (EndState* e : {&upper_[0], &upper_[1], &lower_[0], &lower_[1]}) *e = EndState{};
  set_ = &set;
  width_ = rho_b - rho_a;
  const mechanics::ContactFrame fa = mechanics::contact_frame(set.contact, set.cop, rho_a);
  const mechanics::ContactFrame fb = mechanics::contact_frame(set.contact, set.cop, rho_b);
  ca_ = fa.cos_angle;
  sa_ = fa.sin_angle;
  cb_ = fb.cos_angle;
  sb_ = fb.sin_angle;
  const double half_diagonal = kHalfSqrt2 * set.side;
  double reach = (set.cop - set.contact).norm();
  for (const auto& c : set.centres) reach = std::max(reach, (c - set.contact).norm() + half_diagonal);
  if (set.hull_offsets.size() != set.size() + 1 || set.caps.size() != set.size())
    throw std::invalid_argument("OuterSolver: inconsistent outer set");
  scale_ = reach;
  const size_t n = set.size();
  // Body frame relative to the contact, scaled: frame coordinates are one
  // rotation away (R_a u, R_b u).
  hull_.resize(set.hull_points.size());
  for (size_t k = 0; k < hull_.size(); ++k) hull_[k] = (set.hull_points[k] - set.contact) / scale_;
  square_.resize(n);
  full_.resize(n);
  const double hs = set.side / scale_;
  for (size_t i = 0; i < n; ++i) {
    square_[i] = (set.centres[i] - set.contact) / scale_;
    // Interior cells: the hull is the whole square (children need no clipping).
    const size_t b = set.hull_offsets[i], e = set.hull_offsets[i + 1];
    const mechanics::Vec2 size = geometry::bounding_box(hull_.data() + b, hull_.data() + e).size();
    full_[i] = e - b == 4 && size.x() >= hs * (1 - 1e-12) && size.y() >= hs * (1 - 1e-12);
  }
  const mechanics::Vec2 c = fa.to_frame(set.cop) / scale_;
  copx_ = c.x();
  copy_ = c.y();
  // Scaled leaf area -> cap: area * L^2 / (f area(R)).
  leaf_cap_per_area_ = set.capped() ? scale_ * scale_ / (set.bound_class.fraction * set.region_area) : kInf;
  tau_ = options_.refine_share * (kFarSpatial * hs * hs + kFarRho * width_ * width_);
  nodes_.clear();  // build_columns() builds them for this rho cell (sine cells never need them)
  node_sites_.clear();
}

OuterSolver::LeafGeometry OuterSolver::leaf_geometry(const std::vector<mechanics::Vec2>& poly, double side,
                                                     bool full) const {
  // Linearisation point: the centre of the polygon's bounding box (body
  // frame, relative to the contact, scaled); hd bounds |y - x| over the polygon.
  LeafGeometry g;
  const mechanics::Vec2 centre = geometry::bounding_box(poly).centre();
  g.ux = centre.x();
  g.uy = centre.y();
  const double ux = g.ux, uy = g.uy;
  double hd2 = 0.0;
  for (const auto& v : poly) hd2 = std::max(hd2, (v.x() - ux) * (v.x() - ux) + (v.y() - uy) * (v.y() - uy));
  g.hd = std::sqrt(hd2) * (1.0 + 1e-15);
  g.cxa = ca_ * ux - sa_ * uy;
  g.cya = sa_ * ux + ca_ * uy;
  g.cxb = cb_ * ux - sb_ * uy;
  g.cyb = sb_ * ux + cb_ * uy;
  g.rc = norm_up(g.cxa, g.cya);
  // A box holding the leaf at every rho of the cell (frame a): its centre's
  // arc from frame a to frame b, widened by the circumradius.
  g.box = mechanics::Box{g.cxa, g.cxa, g.cya, g.cya};
  if (width_ > 0.0) g.box = arc_box_ends(g.cxa, g.cya, g.cxb, g.cyb, g.rc);
  g.box.xlo -= g.hd;
  g.box.xhi += g.hd;
  g.box.ylo -= g.hd;
  g.box.yhi += g.hd;
  g.box_reach = mechanics::box_reach(g.box);
  // The leaf's area (capped classes: its mass cap and its error weight).
  g.area = set_->capped() ? (full ? side * side : polygon_area(poly)) : 0.0;
  return g;
}

void OuterSolver::add_node(std::vector<mechanics::Vec2> poly, const mechanics::Vec2& square, double side, bool full) {
  Node node;
  if (poly.size() >= 3) node.g = leaf_geometry(poly, side, full);
  node.poly = std::move(poly);
  node.square = square;
  node.side = side;
  node.full = full;
  nodes_.push_back(std::move(node));
}

void OuterSolver::refine(int cell, int node, int depth, double w, bool upper) {
  // The omega-independent part, kept per rho cell (nodes_).
  const Node& nd = nodes_[static_cast<size_t>(node)];
  const LeafGeometry g = nd.g;
  const double side = nd.side;
  const bool full = nd.full;
  const double ux = g.ux, uy = g.uy, hd = g.hd;
  const double cxa = g.cxa, cya = g.cya, cxb = g.cxb, cyb = g.cyb, rc = g.rc;
  const double r_max = rc + hd;
  const mechanics::Box box = g.box;
  const double d_min = w == 0.0 ? kInf : mechanics::box_to_axis_segment_below(box, -1.0 / w, -1.0 / w);
  const double e_first = mechanics::moment_hessian_bound(r_max, d_min) * hd * hd / 2.0 +
                         (width_ > 0.0 ? mechanics::moment_curvature_bound(r_max, d_min) * width_ * width_ / 8.0
                                       : 0.0) +
                         kOuterRoundoff;
  // Capped classes: a leaf carries at most its own share of the mass, so its
  // error counts in proportion to its area (relative to a whole cell's).
  const double hs = set_->side / scale_;
  const double weight = set_->capped() ? std::min(1.0, g.area / (hs * hs)) : 1.0;
  const mechanics::MomentRange range = mechanics::box_moment_range(box, w, g.box_reach, d_min);
  const double error = std::min(std::isfinite(e_first) ? e_first : kInf, range.hi - range.lo);
  // Over a rho cell a leaf smaller than a quarter of its own sweep (r w) gains
  // nothing by splitting: both bounds are then set by the sweep.
  const bool swept_out = width_ > 0.0 && 8.0 * hd < rc * width_;
  if (depth < options_.max_refine_depth && error * weight > tau_ && !swept_out) {
    if (nd.child < 0) {
      const mechanics::Vec2 square = nd.square;
      const std::vector<mechanics::Vec2> poly = nd.poly;  // nodes_ grows below
      nodes_[static_cast<size_t>(node)].child = static_cast<int>(nodes_.size());
      const double q = 0.25 * side;
      for (int k = 0; k < 4; ++k) {
        const mechanics::Vec2 child(square.x() + ((k & 1) ? q : -q), square.y() + ((k & 2) ? q : -q));
        if (full)
          add_node({{child.x() - q, child.y() - q}, {child.x() + q, child.y() - q}, {child.x() + q, child.y() + q},
                    {child.x() - q, child.y() + q}},
                   child, 0.5 * side, true);
        else
          add_node(mechanics::square_clip(poly, child, 0.5 * side), child, 0.5 * side, false);
      }
    }
    const int first = nodes_[static_cast<size_t>(node)].child;
    for (int k = 0; k < 4; ++k)
      if (nodes_[static_cast<size_t>(first + k)].poly.size() >= 3) refine(cell, first + k, depth + 1, w, upper);
    return;
  }
  ++leaves_;
  // Column group: the cell (uncapped classes: groups only pick one column
  // each for the restricted LP) or, for the fraction class, the leaf itself
  // with its own cap Q = area(leaf polygon) / (f area(R)) (the density bound
  // holds on every subset; the polygon contains the leaf's part of R).
  int group = cell;
  double cap = kInf;
  if (set_->capped()) {
    group = static_cast<int>(group_caps_.size());
    cap = g.area * leaf_cap_per_area_;
    group_caps_.push_back(cap);
  }
  // Sites (body offsets from the linearisation point) and their mass caps.
  // Capped class, whole square (side s, so density <= Q / s^2 on it): a mass
  // q has its centre within (s/2) phi(q) / q of the centre per body axis,
  // phi(q) = q (1 - q/Q) (the farthest slab; a part of the square can only
  // do less), and phi <= min(q, Q/4, Q - q) (tangents at 0, Q/2, Q): the
  // (mass, first moment) pairs lie in the hull of the origin, the corners
  // at mass Q/4 (offsets s/2), the corners at 3Q/4 (offsets s/6) and the
  // centre at Q. A mass u_k on site k uses u_k / cap_k of the group:
  // sum_k u_k / cap_k <= 1. A full cell is thus pinned to its centre, where
  // vertex columns would let it shift by s/2 (an O(h) error). Otherwise: the
  // polygon's vertices, each with the group's cap.
  if (nd.sites < 0) {  // the sites in both frames, once per rho cell
    make_sites(nd.poly, ux, uy, side, set_->capped() && full, 1.0);
    Node& leaf = nodes_[static_cast<size_t>(node)];
    leaf.sites = static_cast<int>(node_sites_.size());
    leaf.site_count = static_cast<int>(sites_.size());
    for (const Site& st : sites_) {
      const double oxa = ca_ * st.dx - sa_ * st.dy, oya = sa_ * st.dx + ca_ * st.dy;
      const double oxb = cb_ * st.dx - sb_ * st.dy, oyb = sb_ * st.dx + cb_ * st.dy;
      node_sites_.push_back({cxa + oxa, cya + oya, oxa, oya, oxb, oyb, st.cap});
    }
  }
  const NodeSite* sites = node_sites_.data() + nd.sites;
  const size_t count = static_cast<size_t>(nd.site_count);
  bool first = std::isfinite(e_first);
  const double sign = upper ? 1.0 : -1.0;
  const size_t begin = columns_.size();
  if (first) {
    const mechanics::MomentGradient ga = mechanics::moment_gradient(cxa, cya, w);
    const mechanics::MomentGradient gb = mechanics::moment_gradient(cxb, cyb, w);
    double worst = upper ? -kInf : kInf;
    columns_.resize(begin + count);  // written in place (push_back was not inlined here)
    Column* out = columns_.data() + begin;
    for (size_t k = 0; k < count; ++k) {
      const NodeSite& st = sites[k];
      const double va = ga.g + ga.gx * st.oxa + ga.gy * st.oya + sign * e_first;
      const double vb = gb.g + gb.gx * st.oxb + gb.gy * st.oyb + sign * e_first;
      worst = upper ? std::max({worst, va, vb}) : std::min({worst, va, vb});
      *out++ = Column{st.x, st.y, sign * va, sign * vb, st.cap * cap, leaves_ - 1, group, cell};
    }
    // Keep the tighter of the two valid forms (one form for both ends).
    if (upper ? worst > range.hi : worst < range.lo) {
      first = false;
      columns_.resize(begin);
    }
  }
  if (!first) {
    const double v = upper ? range.hi : range.lo;
    columns_.resize(begin + count);
    Column* out = columns_.data() + begin;
    for (size_t k = 0; k < count; ++k)
      *out++ = Column{sites[k].x, sites[k].y, sign * v, sign * v, sites[k].cap * cap, leaves_ - 1, group, cell};
  }
}

void OuterSolver::order_by_mass() {
  // Within each group (contiguous), column indices by increasing mass cap,
  // then index: price() walks them instead of sorting on every call
  // (uncapped classes: every cap is +inf, the order is the columns' own).
  const size_t m = columns_.size();
  mass_order_.resize(m);
  for (size_t k = 0; k < m; ++k) mass_order_[k] = static_cast<int>(k);
  group_end_.clear();
  const bool capped = set_->capped();
  for (size_t k0 = 0; k0 < m;) {
    size_t k1 = k0;
    const int group = columns_[k0].cell;
    while (k1 < m && columns_[k1].cell == group) ++k1;
    // make_sites() emits the sites by increasing cap already (pinned squares:
    // Q/4, 3Q/4, Q; polygons: one cap), so the sort is normally skipped.
    auto by_mass = [this](int a, int b) {
      const double ma = columns_[static_cast<size_t>(a)].cap, mb = columns_[static_cast<size_t>(b)].cap;
      return ma != mb ? ma < mb : a < b;
    };
    const auto first = mass_order_.begin() + static_cast<long>(k0), last = mass_order_.begin() + static_cast<long>(k1);
    if (capped && !std::is_sorted(first, last, by_mass)) std::sort(first, last, by_mass);
    k0 = k1;
    group_end_.push_back(static_cast<int>(k1));
  }
  // The columns' positions and caps in that order, contiguous for price().
  mo_x_.resize(m);
  mo_y_.resize(m);
  mo_cap_.resize(m);
  for (size_t i = 0; i < m; ++i) {
    const Column& c = columns_[static_cast<size_t>(mass_order_[i])];
    mo_x_[i] = c.x;
    mo_y_[i] = c.y;
    mo_cap_[i] = c.cap;
  }
}

void OuterSolver::make_sites(const std::vector<mechanics::Vec2>& poly, double ux, double uy, double side, bool pinned,
                             double cap) {
  const double h2 = 0.5 * side;
  if (pinned) {
    sites_.resize(9);
    for (int k = 0; k < 4; ++k) sites_[k] = {(k & 1) ? h2 : -h2, (k & 2) ? h2 : -h2, 0.25 * cap};
    for (int k = 0; k < 4; ++k) sites_[4 + k] = {(k & 1) ? h2 / 3 : -h2 / 3, (k & 2) ? h2 / 3 : -h2 / 3, 0.75 * cap};
    sites_[8] = {0.0, 0.0, cap};
  } else {
    sites_.resize(poly.size());
    for (size_t k = 0; k < poly.size(); ++k) sites_[k] = {poly[k].x() - ux, poly[k].y() - uy, cap};
  }
}

void OuterSolver::build_columns(double w, bool upper) {
  columns_.clear();
  group_caps_.clear();
  leaves_ = 0;
  const double hs = set_->side / scale_;
  const size_t n = set_->size();
  if (nodes_.empty()) {
    // The cells themselves (their children follow on demand, see Node).
    nodes_.reserve(4 * n);
    for (size_t i = 0; i < n; ++i)
      add_node({hull_.begin() + static_cast<long>(set_->hull_offsets[i]),
                hull_.begin() + static_cast<long>(set_->hull_offsets[i + 1])},
               square_[i], hs, full_[i] != 0);
  }
  for (size_t i = 0; i < n; ++i) refine(static_cast<int>(i), static_cast<int>(i), 0, w, upper);
  if (!set_->capped()) group_caps_.assign(set_->size(), kInf);
  order_by_mass();
}

double OuterSolver::price(const std::vector<double>& v, double lx, double ly) {
  // Uncapped: a_i = max over the cell's columns of v - lambda . y (a cell's
  // columns are contiguous), the chosen column per cell (column generation
  // reads it), K = max_i a_i. Capped: the knapsack below.
  ++prices_;
  const bool capped = set_->capped();
  double best_any = -kInf;
  chosen_.clear();
  if (!capped) {
    // Groups end at group_end_, positions in mo_x_, mo_y_ (column order: order_by_mass()).
    const double* mx = mo_x_.data();
    const double* my = mo_y_.data();
    size_t k = 0;
    for (const int group_end : group_end_) {
      const size_t k1 = static_cast<size_t>(group_end);
      double a = -kInf;
      size_t arg = k;
      for (; k < k1; ++k) {
        const double ak = v[k] - lx * mx[k] - ly * my[k];
        if (ak > a) {
          a = ak;
          arg = k;
        }
      }
      chosen_.push_back(static_cast<int>(arg));
      best_any = std::max(best_any, a);
    }
  }
  double k_value = best_any;
  if (capped) {
    // Per group the upper concave envelope of (0, 0) and the points
    // (cap_k, cap_k a_k) (the best value of a group mass m: sum_k u_k/cap_k
    // <= 1 mixes its sites with the origin); the knapsack takes the
    // envelopes' pieces by decreasing slope until the mass is 1.
    pieces_.clear();
    const double* mv = mo_v_.data();
    const double* mx = mo_x_.data();
    const double* my = mo_y_.data();
    const double* mcap = mo_cap_.data();
    size_t k0 = 0;
    for (const int group_end : group_end_) {
      const size_t k1 = static_cast<size_t>(group_end);
      // Per distinct mass (in increasing order: mass_order_, fixed per build)
      // the best point, the lowest column among equal values: what sorting
      // by (mass, -value, column) and keeping the first of each mass gave.
      // (Raw arrays: this runs once per group and price call, and the
      // vectors' push_back was not inlined; mo_* are the columns in
      // mass_order_, mo_v_ the values v in that order.)
      if (hull_pts_.size() < k1 - k0) hull_pts_.resize(k1 - k0);
      if (chain_.size() < k1 - k0 + 1) chain_.resize(k1 - k0 + 1);
      HullPoint* pts = hull_pts_.data();
      size_t npts = 0;
      for (size_t i = k0; i < k1;) {
        const double mass = mcap[i];
        HullPoint best{mass, mass * (mv[i] - lx * mx[i] - ly * my[i]), mass_order_[i]};
        for (++i; i < k1 && mcap[i] == mass; ++i) {
          const double value = mass * (mv[i] - lx * mx[i] - ly * my[i]);
          if (value > best.value || (value == best.value && mass_order_[i] < best.column))
            best = {mass, value, mass_order_[i]};
        }
        pts[npts++] = best;
      }
      HullPoint* chain = chain_.data();
      size_t nchain = 1;
      chain[0] = HullPoint{0.0, 0.0, -1};
      for (size_t ip = 0; ip < npts; ++ip) {
        const HullPoint& p = pts[ip];
        if (p.mass == chain[nchain - 1].mass) continue;  // a zero mass: the origin is better
        while (nchain >= 2) {
          const HullPoint& o = chain[nchain - 2];
          const HullPoint& q = chain[nchain - 1];
          // Drop q unless it lies strictly above the chord o -> p.
          if ((q.mass - o.mass) * (p.value - o.value) - (q.value - o.value) * (p.mass - o.mass) >= 0.0) --nchain;
          else break;
        }
        chain[nchain++] = p;
      }
      for (size_t i = 1; i < nchain; ++i) {
        const double length = chain[i].mass - chain[i - 1].mass;
        pieces_.push_back({(chain[i].value - chain[i - 1].value) / length, length, columns_[k0].cell,
                           static_cast<int>(i), chain[i - 1].column, chain[i].column});
      }
      k0 = k1;
    }
    auto by_slope = [](const Piece& p, const Piece& q) {
      if (p.slope != q.slope) return p.slope > q.slope;
      return p.group != q.group ? p.group < q.group : p.order < q.order;
    };
    double mass = 0.0, sum = 0.0;
    solution_x_ = solution_y_ = solution_value_ = 0.0;
    // A point of a piece: (cap, cap * y, cap * v) of its column (origin: 0).
    auto moment_of = [&](int k, double& mx, double& my, double& mv) {
      if (k < 0) {
        mx = my = mv = 0.0;
        return;
      }
      const Column& c = columns_[static_cast<size_t>(k)];
      mx = c.cap * c.x;
      my = c.cap * c.y;
      mv = c.cap * v[static_cast<size_t>(k)];
    };
    auto take_piece = [&](const Piece& p, double take) {
      const double t = take / p.length;
      double ax, ay, av, bx, by, bv;
      moment_of(p.from, ax, ay, av);
      moment_of(p.to, bx, by, bv);
      if (record_) {  // the piece moves weight t cap from its `from` column to its `to` column
        if (p.from >= 0) record_->emplace_back(p.from, -t * columns_[static_cast<size_t>(p.from)].cap);
        record_->emplace_back(p.to, t * columns_[static_cast<size_t>(p.to)].cap);
      }
      sum += take * p.slope;
      mass += take;
      solution_x_ += t * (bx - ax);
      solution_y_ += t * (by - ay);
      solution_value_ += t * (bv - av);
    };
    // Weighted quickselect over list[lo, hi) instead of a full sort (the sort
    // was most of the time): a range is split at its median; the steeper half
    // is taken whole if the mass stays below 1, else the search goes into it,
    // until the piece where the mass reaches 1 is in a short range. Within a
    // group slopes strictly decrease, so its pieces are taken in order.
    auto select_and_take = [&](std::vector<Piece>& list, size_t lo, size_t hi) {
      const size_t end = hi;
      while (hi - lo > 32) {
        const size_t mid = lo + (hi - lo) / 2;
        std::nth_element(list.begin() + static_cast<long>(lo), list.begin() + static_cast<long>(mid),
                         list.begin() + static_cast<long>(hi), by_slope);
        double m_top = 0.0;
        for (size_t i = lo; i < mid; ++i) m_top += list[i].length;
        if (mass + m_top >= 1.0) {
          hi = mid;
        } else {
          for (size_t i = lo; i < mid; ++i) take_piece(list[i], list[i].length);
          lo = mid;
        }
      }
      std::sort(list.begin() + static_cast<long>(lo), list.begin() + static_cast<long>(hi), by_slope);
      for (size_t i = lo; i < hi && mass < 1.0; ++i) take_piece(list[i], std::min(list[i].length, 1.0 - mass));
      if (mass < 1.0 && hi < end) {
        // Round-off at the split: continue into the rest in order.
        std::sort(list.begin() + static_cast<long>(hi), list.begin() + static_cast<long>(end), by_slope);
        for (size_t i = hi; i < end && mass < 1.0; ++i) take_piece(list[i], std::min(list[i].length, 1.0 - mass));
      }
    };
    // Many pieces: first a band of slopes around the one where the mass
    // reaches 1, estimated from every kPieceSample-th piece. Every piece
    // steeper than the band is taken whole, in any order; the band is
    // selected as above. Valid when the steeper pieces' mass stays below 1
    // and the band's brings it to 1 (then the band holds the split, and every
    // tie with it); otherwise the accumulators are reset and the whole list
    // is selected. Either way the fill is the same up to summation order.
    bool done = false;
    if (pieces_.size() >= 8 * kPieceSample) {
      sample_.clear();
      for (size_t i = 0; i < pieces_.size(); i += kPieceSample) sample_.push_back({pieces_[i].slope, pieces_[i].length});
      std::sort(sample_.begin(), sample_.end(), [](const SlopeLength& p, const SlopeLength& q) { return p.slope > q.slope; });
      double cum = 0.0, top = kInf, bottom = -kInf;
      for (const SlopeLength& p : sample_) {
        cum += kPieceSample * p.length;
        if (cum < kBandLow) top = p.slope;  // the band starts below this slope
        if (cum >= kBandHigh) {
          bottom = p.slope;
          break;
        }
      }
      band_.clear();
      double band_mass = 0.0;
      for (const Piece& p : pieces_) {
        if (p.slope > top) {
          take_piece(p, p.length);
        } else if (p.slope >= bottom) {
          band_.push_back(p);
          band_mass += p.length;
        }
      }
      if (mass < 1.0 && mass + band_mass >= 1.0) {
        select_and_take(band_, 0, band_.size());
        done = mass >= 1.0;
      }
      if (!done) {  // the estimate missed: start again over the whole list
        mass = sum = 0.0;
        solution_x_ = solution_y_ = solution_value_ = 0.0;
        if (record_) record_->clear();
      }
    }
    if (!done) select_and_take(pieces_, 0, pieces_.size());
    if (mass < 1.0) return kInf;  // caps sum to 1 / f >= 1: unreachable
    k_value = sum;
  }
  return lx * copx_ + ly * copy_ + k_value + 4.0 * kOuterRoundoff * (1.0 + std::abs(lx) + std::abs(ly));
}

ThreeRowSimplex::Status OuterSolver::solve_every_column(const std::vector<double>& v, double& lx, double& ly,
                                                        double& value) {
  // Every column, each capped by its own u_k alone (group rows dropped: a
  // relaxation): infeasible proves the continuum class empty; else its
  // duals are a lambda to start from.
  const size_t m = columns_.size();
  px_.resize(m);
  py_.resize(m);
  cap_.resize(m);
  cost_.resize(m);
  for (size_t k = 0; k < m; ++k) {
    px_[k] = columns_[k].x;
    py_[k] = columns_[k].y;
    cap_[k] = columns_[k].cap;
    cost_[k] = -v[k];
  }
  ThreeRowSimplex lp;
  const auto status = lp.solve({px_.data(), py_.data(), cap_.data(), static_cast<int>(m)}, cost_.data(),
                               Eigen::Vector3d(1.0, copx_, copy_));
  if (status == ThreeRowSimplex::Status::Optimal) {
    const Eigen::Vector3d pi = lp.duals();
    lx = -pi[1];
    ly = -pi[2];
    value = -lp.objective();
  }
  return status;
}

double OuterSolver::end_certificate(const std::vector<double>& v, EndState& end, bool& empty, double& primal) {
  const Eigen::Vector3d b(1.0, copx_, copy_);
  const size_t groups = group_caps_.size();
  double best = kInf;
  // Column generation: each round's restricted LP holds, per group, the best
  // column under the current lambda, plus the columns the previous round's
  // solution used elsewhere in their group (capped at their weight, the main
  // column at the rest of the group's cap). The previous solution stays
  // feasible, so the restricted value (a lower bound) never falls; any lambda
  // gives a certificate (an upper bound), and the rounds stop when they meet.
  if (set_->capped()) return capped_certificate(v, end, empty, primal);
  std::vector<std::pair<int, double>> kept;  // (column, weight) of the last solution
  for (int round = 0; round <= options_.max_rounds; ++round) {
    best = std::min(best, price(v, end.lx, end.ly));
    if (best - primal <= kOuterRoundoff * 16.0 || round == options_.max_rounds) break;
    if (sign_only_ && (best < 0.0 || primal >= 0.0)) break;  // the sign is decided
    rx_.clear();
    ry_.clear();
    rcap_.clear();
    rcost_.clear();
    rmap_.clear();
    used_.assign(groups, 0.0);
    for (const auto& [k, w] : kept)
      if (chosen_[static_cast<size_t>(columns_[static_cast<size_t>(k)].cell)] != k)
        used_[static_cast<size_t>(columns_[static_cast<size_t>(k)].cell)] += w;
    auto add = [&](int k, double cap) {
      rx_.push_back(columns_[static_cast<size_t>(k)].x);
      ry_.push_back(columns_[static_cast<size_t>(k)].y);
      rcap_.push_back(cap);
      rcost_.push_back(-v[static_cast<size_t>(k)]);
      rmap_.push_back(k);
    };
    for (size_t g = 0; g < groups; ++g) add(chosen_[g], std::max(0.0, group_caps_[g] - used_[g]));
    for (const auto& [k, w] : kept)
      if (chosen_[static_cast<size_t>(columns_[static_cast<size_t>(k)].cell)] != k)
        add(k, std::isfinite(group_caps_[static_cast<size_t>(columns_[static_cast<size_t>(k)].cell)]) ? w : kInf);
    const auto s = end.lp.solve({rx_.data(), ry_.data(), rcap_.data(), static_cast<int>(rx_.size())}, rcost_.data(), b);
    if (s == ThreeRowSimplex::Status::Optimal) {
      primal = std::max(primal, -end.lp.objective());
      const Eigen::Vector3d pi = end.lp.duals();
      end.lx = -pi[1];
      end.ly = -pi[2];
      kept.clear();
      for (const auto& e : end.lp.support()) kept.emplace_back(rmap_[static_cast<size_t>(e.column)], e.value);
      continue;
    }
    // One column per cell is too few (a CoP near the class's limit).
    double value = 0.0;
    const auto fs = solve_every_column(v, end.lx, end.ly, value);
    if (fs == ThreeRowSimplex::Status::Infeasible) {
      empty = true;
      return kInf;
    }
    if (fs != ThreeRowSimplex::Status::Optimal) break;
    primal = std::max(primal, value);  // uncapped (capped classes returned above): the relaxation itself
  }
  return best;
}

double OuterSolver::capped_certificate(const std::vector<double>& v, EndState& end, bool& empty, double& primal) {
  // Dantzig-Wolfe on the group caps. Without the CoP rows the feasible set
  // {w >= 0, sum w = 1, group sums <= caps} has the greedy knapsack fills as
  // its extreme points; the master LP mixes the fills found so far (columns
  // (1, CoP of the fill), value of the fill: three rows, uncapped), its CoP
  // duals price the next fill (price()), which is also the certificate of
  // that lambda. Master value: a lower bound; certificate: an upper bound.
  const Eigen::Vector3d b(1.0, copx_, copy_);
  double best = kInf;
  mx_.clear();
  my_.clear();
  mcost_.clear();
  mo_v_.resize(v.size());
  for (size_t i = 0; i < v.size(); ++i) mo_v_[i] = v[static_cast<size_t>(mass_order_[i])];  // price()'s order
  std::vector<Fill> fills;  // the master's columns, in the order of mx_, my_, mcost_
  // A fill equal to a column the master has already adds nothing but a
  // degenerate tie (many equal and clustered columns can make the master's
  // simplex cycle): it is dropped.
  auto known_column = [&](double x, double y, double cost) {
    for (size_t j = 0; j < mx_.size(); ++j)
      if (mx_[j] == x && my_[j] == y && mcost_[j] == cost) return true;
    return false;
  };
  auto add_fill = [&](double lx, double ly) {
    fills.emplace_back();
    fills.back().weights.reserve(record_capacity_);  // fills of one set are of similar size
    record_ = &fills.back().weights;
    best = std::min(best, price(v, lx, ly));
    record_ = nullptr;
    record_capacity_ = std::max(record_capacity_, fills.back().weights.size());
    if (known_column(solution_x_, solution_y_, -solution_value_)) {
      fills.pop_back();
      return;
    }
    mx_.push_back(solution_x_);
    my_.push_back(solution_y_);
    mcost_.push_back(-solution_value_);
  };
  // Seeds: none and steep multipliers in eight directions (fills pushed to
  // the region's extremes, so that the CoP is surrounded).
  auto add_seeds = [&] {
    add_fill(0.0, 0.0);
    for (int k = 0; k < 8; ++k) add_fill(1e3 * std::cos(k * kPi / 4), 1e3 * std::sin(k * kPi / 4));
  };
  // The last multipliers first: a search needing only the sign stops at the
  // first negative certificate (most often this one: neighbouring omegas
  // share them).
  add_fill(end.lx, end.ly);
  if (sign_only_ && best < 0.0) return best;
  // The previous evaluation's fills, valued at v: certify_columns() has
  // carried the pool onto these columns (carry_pools()), so they are
  // feasible points here too, and a master over them starts at (a lower
  // bound near) the optimum instead of at the seeds. Without a pool, or when
  // the pool's CoPs do not surround the CoP, the seeds.
  const bool pooled = !end.pool.empty();
  for (Fill& f : end.pool) {
    double value = 0.0, x = 0.0, y = 0.0;
    for (const auto& [k, w] : f.weights) {
      const Column& c = columns_[static_cast<size_t>(k)];
      value += w * v[static_cast<size_t>(k)];
      x += w * c.x;
      y += w * c.y;
    }
    if (known_column(x, y, -value)) continue;
    mx_.push_back(x);
    my_.push_back(y);
    mcost_.push_back(-value);
    fills.push_back(std::move(f));
  }
  end.pool.clear();
  const size_t pool_end = fills.size();  // fills [1, pool_end) came from the pool
  // The fills price() records from here on are compacted when kept (the
  // first one, of the last multipliers, is kept as recorded: its entries
  // may repeat a column, which every reader sums).
  size_t first_new = pool_end;
  bool seeded = !pooled, fell_back = false, pool_dropped = false;
  std::vector<int> support;  // the last optimal master's fills
  if (!pooled) add_seeds();
  if (!(sign_only_ && best < 0.0)) {
    for (int round = 0; round < options_.max_rounds * 3; ++round) {
      minf_.assign(mx_.size(), kInf);
      ThreeRowSimplex master;
      const auto s = master.solve({mx_.data(), my_.data(), minf_.data(), static_cast<int>(mx_.size())}, mcost_.data(), b);
      if (s != ThreeRowSimplex::Status::Optimal) {
        if (!seeded) {  // the pool does not surround the CoP: the seeds
          seeded = true;
          add_seeds();
          if (sign_only_ && best < 0.0) break;
          continue;
        }
        if (s == ThreeRowSimplex::Status::IterationLimit && pooled && !pool_dropped) {
          // The master did not converge (near-equal fills: ill-conditioned
          // bases); start it again without the pool, as without one.
          pool_dropped = true;
          const auto from = static_cast<long>(1), to = static_cast<long>(pool_end);
          fills.erase(fills.begin() + from, fills.begin() + to);
          mx_.erase(mx_.begin() + from, mx_.begin() + to);
          my_.erase(my_.begin() + from, my_.begin() + to);
          mcost_.erase(mcost_.begin() + from, mcost_.begin() + to);
          support.clear();
          first_new = 1;
          continue;
        }
        // No mix of the seeds has the CoP. (The every-column value relaxes
        // the group rows: not attained, so not a primal value here.)
        double lx = 0.0, ly = 0.0, value = 0.0;
        const auto fs = solve_every_column(v, lx, ly, value);
        if (fs == ThreeRowSimplex::Status::Infeasible) {
          empty = true;
          return kInf;
        }
        if (fs != ThreeRowSimplex::Status::Optimal || fell_back) break;
        fell_back = true;
        add_fill(lx, ly);
        continue;
      }
      primal = std::max(primal, -master.objective());
      support.clear();
      for (const auto& e : master.support()) support.push_back(e.column);
      const Eigen::Vector3d pi = master.duals();
      end.lx = -pi[1];
      end.ly = -pi[2];
      add_fill(end.lx, end.ly);
      if (best - primal <= kFillGap) break;
      if (sign_only_ && (best < 0.0 || primal >= 0.0)) break;  // the sign is decided
    }
  }
  // The next pool: the last master's support (a mix of it has the CoP, so
  // the next master is usually feasible from the start: a rotation to the
  // next rho cell moves the CoP and the fills' CoPs together) and the most
  // recent fills.
  std::vector<char> keep(fills.size(), 0);
  size_t kept = 0;
  for (const int j : support) {
    if (!keep[static_cast<size_t>(j)]) ++kept;
    keep[static_cast<size_t>(j)] = 1;
  }
  for (size_t j = fills.size(); j-- > 0 && kept < kPoolFills;)
    if (!keep[j]) {
      keep[j] = 1;
      ++kept;
    }
  for (size_t j = 0; j < fills.size(); ++j) {
    if (!keep[j]) continue;
    if (j >= first_new) compact(fills[j]);
    end.pool.push_back(std::move(fills[j]));
  }
  return best;
}

OuterSolver::Certificate OuterSolver::evaluate_scaled(double w, bool upper) {
  build_columns(w, upper);
  return certify_columns(upper);
}

OuterSolver::Certificate OuterSolver::evaluate_sine(double nu, bool upper) {
  build_sine_columns(nu, upper);
  if (!sine_valid_) return Certificate{};  // ok = false: the search treats nu as unproven
  return certify_columns(upper);
}

void OuterSolver::build_sine_columns(double nu, bool upper) {
  // 6 in the header; leaves are the cells themselves (no refinement: the COR
  // is beyond the region on the whole cell).
  columns_.clear();
  group_caps_.clear();
  leaves_ = 0;
  sine_valid_ = true;
  const double u = std::max(0.0, -nu);
  const double hs = set_->side / scale_;
  const double rho_lift = 0.25 * width_ * width_;  // times r_L^2: the interpolation error of x2^2 over J
  const bool capped = set_->capped();
  std::vector<mechanics::Vec2> poly;
  for (size_t i = 0; i < set_->size(); ++i) {
    poly.assign(hull_.begin() + static_cast<long>(set_->hull_offsets[i]),
                hull_.begin() + static_cast<long>(set_->hull_offsets[i + 1]));
    const mechanics::Vec2 centre = geometry::bounding_box(poly).centre();
    const double ux = centre.x(), uy = centre.y();
    double r2 = 0.0;
    for (const auto& v : poly) r2 = std::max(r2, v.squaredNorm());
    const double r_leaf = std::sqrt(r2) * (1.0 + 1e-15);
    // I's range on the leaf and the cell (6 in the header): a = omega x1 over
    // omega = nu s, s in [s_lo, s_hi], and x1 over the vertices' arcs.
    double x1lo = kInf, x1hi = -kInf;
    for (const auto& v : poly) {
      const double vx = ca_ * v.x() - sa_ * v.y(), vy = sa_ * v.x() + ca_ * v.y();
      const double wx = cb_ * v.x() - sb_ * v.y(), wy = sb_ * v.x() + cb_ * v.y();
      const mechanics::Box box = arc_box_ends(vx, vy, wx, wy, norm_up(v.x(), v.y()));
      x1lo = std::min(x1lo, box.xlo);
      x1hi = std::max(x1hi, box.xhi);
    }
    const double om_a = nu * sine_slo_, om_b = nu * sine_shi_;
    const double a_min = std::min({om_a * x1lo, om_a * x1hi, om_b * x1lo, om_b * x1hi});
    const double a_max = std::max({om_a * x1lo, om_a * x1hi, om_b * x1lo, om_b * x1hi});
    const double b_max = std::max(om_a * om_a, om_b * om_b) * r2;
    if (!(1.0 + 2.0 * a_min >= kSineMinQ)) sine_valid_ = false;  // no certificate at this nu
    const double f3 = upper ? sine_integral(2.0 * a_min) * (1.0 + 1e-14)
                            : sine_integral(2.0 * a_max + b_max) * (1.0 - 1e-14);
    const bool full = full_[i] != 0;
    int group = static_cast<int>(i);
    double cap = kInf;
    if (capped) {
      group = static_cast<int>(group_caps_.size());
      cap = (full ? hs * hs : polygon_area(poly)) * leaf_cap_per_area_;
      group_caps_.push_back(cap);
    }
    const bool pinned = capped && full;
    make_sites(poly, ux, uy, hs, pinned, cap);
    const double lift = r_leaf * r_leaf * rho_lift + (upper && pinned ? 0.5 * hs * hs : 0.0);
    const double aa = sa_ * ux + ca_ * uy, ab = sb_ * ux + cb_ * uy;  // x2 of the centre at the ends
    ++leaves_;
    for (const Site& st : sites_) {
      const double px = ux + st.dx, py = uy + st.dy;
      const double x2a = sa_ * px + ca_ * py, x2b = sb_ * px + cb_ * py;
      double va, vb;
      if (upper) {
        va = u * f3 * (x2a * x2a + lift);
        vb = u * f3 * (x2b * x2b + lift);
        va += kOuterRoundoff * (1.0 + va) - sine_d_;
        vb += kOuterRoundoff * (1.0 + vb) - sine_d_;
      } else {
        const double la = u * f3 * (2.0 * aa * x2a - aa * aa - lift);
        const double lb = u * f3 * (2.0 * ab * x2b - ab * ab - lift);
        va = -la + kOuterRoundoff * (1.0 + std::abs(la)) + sine_d_;
        vb = -lb + kOuterRoundoff * (1.0 + std::abs(lb)) + sine_d_;
      }
      columns_.push_back(Column{ca_ * px - sa_ * py, x2a, va, vb, st.cap, leaves_ - 1, group, static_cast<int>(i)});
    }
  }
  if (!capped) group_caps_.assign(set_->size(), kInf);
  order_by_mass();
}

void OuterSolver::compact(Fill& f) {
  // One entry per column (price() records each piece's two ends; most
  // cancel), in the order the columns were first met.
  dense_.resize(columns_.size(), 0.0);
  std::vector<std::pair<int, double>> out;
  for (const auto& [k, w] : f.weights) {
    double& d = dense_[static_cast<size_t>(k)];
    if (d == 0.0) out.emplace_back(k, 0.0);
    d += w;
  }
  size_t n = 0;
  for (auto& [k, w] : out) {
    w = dense_[static_cast<size_t>(k)];
    dense_[static_cast<size_t>(k)] = 0.0;
    if (w != 0.0) out[n++] = {k, w};
  }
  out.resize(n);
  f.weights.swap(out);
}

void OuterSolver::carry_pools(bool upper) {
  // A fill is a point w of {w >= 0, sum w = 1, sum_{k in G} w_k / u_k <= 1}:
  // only the columns' caps and groups decide whether it is one (the CoP and
  // the value are recomputed from the weights by capped_certificate()). A
  // cell whose columns have the same caps and group layout as before keeps
  // its weights; in a cell refined otherwise the fill's mass q_i of the cell
  // is spread over the new leaves in proportion to their caps (the caps sum
  // to the cell's area / (f area(R)) >= q_i either way), each share on the
  // leaf's column with the group's whole cap (a pinned square's centre, a
  // polygon's first vertex). Any feasible points serve (they only start the
  // master; its value is attained by them, the certificates come from price()).
  std::vector<ColumnLayout>& known = pool_layout_[upper ? 1 : 0];
  EndState* ends = upper ? upper_ : lower_;
  auto same = [](const Column& p, const ColumnLayout& q) { return p.cap == q.cap && p.cell == q.group; };
  if (std::equal(columns_.begin(), columns_.end(), known.begin(), known.end(), same)) return;
  const size_t n = set_->size();
  auto cell_begins = [n](const auto& cols, std::vector<int>& begin) {
    begin.assign(n + 1, static_cast<int>(cols.size()));
    for (size_t k = cols.size(); k-- > 0;) begin[static_cast<size_t>(cols[k].region_cell)] = static_cast<int>(k);
    for (size_t i = n; i-- > 0;) begin[i] = std::min(begin[i], begin[i + 1]);
  };
  const bool carry = !known.empty() && (!ends[0].pool.empty() || !ends[1].pool.empty());
  if (carry) {
    cell_begins(known, old_begin_);
    cell_begins(columns_, new_begin_);
    // carry_map_[old column]: its new column, or -1 - cell when the cell changed.
    carry_map_.assign(known.size(), 0);
    spread_.clear();
    spread_begin_.assign(n + 1, 0);
    for (size_t i = 0; i < n; ++i) {
      const int ob = old_begin_[i], oe = old_begin_[i + 1], nb = new_begin_[i], ne = new_begin_[i + 1];
      bool kept = oe - ob == ne - nb;
      for (int j = 0; kept && j < oe - ob; ++j) {
        const ColumnLayout& p = known[static_cast<size_t>(ob + j)];
        const Column& q = columns_[static_cast<size_t>(nb + j)];
        kept = p.cap == q.cap &&
               p.group - known[static_cast<size_t>(ob)].group == q.cell - columns_[static_cast<size_t>(nb)].cell;
      }
      for (int j = ob; j < oe; ++j) carry_map_[static_cast<size_t>(j)] = kept ? nb + (j - ob) : -1 - static_cast<int>(i);
      // A changed cell's shares, once for every fill: per new group, its
      // first column with the group's whole cap and cap / (the cell's caps).
      spread_begin_[i] = static_cast<int>(spread_.size());
      if (kept || ob == oe) continue;
      double caps = 0.0;
      for (int k = nb; k < ne; ++k)
        if (k == nb || columns_[static_cast<size_t>(k)].cell != columns_[static_cast<size_t>(k - 1)].cell)
          caps += group_caps_[static_cast<size_t>(columns_[static_cast<size_t>(k)].cell)];
      if (!(caps > 0.0)) continue;  // no leaves now: a fill with mass here is dropped below
      int group = -1;  // the last group given its share
      for (int k = nb; k < ne; ++k) {
        const Column& c = columns_[static_cast<size_t>(k)];
        const double cap = group_caps_[static_cast<size_t>(c.cell)];
        if (c.cell != group && c.cap == cap) {
          spread_.push_back({k, cap / caps});
          group = c.cell;
        }
      }
    }
    spread_begin_[n] = static_cast<int>(spread_.size());
    carry_mass_.assign(n, 0.0);
    std::vector<int> touched;
    for (EndState* e : {&ends[0], &ends[1]}) {
      std::vector<Fill> carried;
      for (Fill& f : e->pool) {
        Fill g;
        touched.clear();
        for (const auto& [k, w] : f.weights) {
          const int to = carry_map_[static_cast<size_t>(k)];
          if (to >= 0) {
            g.weights.emplace_back(to, w);
          } else {
            const size_t i = static_cast<size_t>(-1 - to);
            if (carry_mass_[i] == 0.0) touched.push_back(static_cast<int>(i));
            carry_mass_[i] += w;
          }
        }
        bool ok = true;
        for (const int ti : touched) {
          const size_t i = static_cast<size_t>(ti);
          const double q = carry_mass_[i];
          carry_mass_[i] = 0.0;
          if (!(q > 0.0)) continue;  // entries that cancel
          const int b = spread_begin_[i], e = spread_begin_[i + 1];
          if (b == e) ok = false;  // the cell has no leaves now: the mass has nowhere to go
          for (int k = b; k < e; ++k) g.weights.emplace_back(spread_[k].column, q * spread_[k].share);
        }
        if (ok) carried.push_back(std::move(g));
      }
      e->pool.swap(carried);
    }
  } else {
    ends[0].pool.clear();
    ends[1].pool.clear();
  }
  known.resize(columns_.size());
  for (size_t k = 0; k < columns_.size(); ++k) known[k] = {columns_[k].cap, columns_[k].cell, columns_[k].region_cell};
}

OuterSolver::Certificate OuterSolver::certify_columns(bool upper) {
  Certificate c;
  const int prices_before = prices_;
  const size_t m = columns_.size();
  va_.resize(m);
  vb_.resize(m);
  for (size_t k = 0; k < m; ++k) {
    va_[k] = columns_[k].va;
    vb_[k] = columns_[k].vb;
  }
  double primal_a = -kInf, primal_b = -kInf;
  EndState* ends = upper ? upper_ : lower_;
  if (set_->capped()) carry_pools(upper);
  double value = end_certificate(va_, ends[0], c.empty, primal_a);
  if (width_ > 0.0 && !c.empty && !(sign_only_ && !(value < 0.0)))  // end a unproven: so is the max
    value = std::max(value, end_certificate(vb_, ends[1], c.empty, primal_b));
  c.ok = std::isfinite(value) && !c.empty;
  c.value = value;  // max form: an upper bound on max of the (negated, for lower) moment
  c.primal = std::max(primal_a, primal_b);
  c.prices = prices_ - prices_before;
  return c;
}

OuterSolver::Certificate OuterSolver::certificate(const mechanics::OuterSet& set, double rho_a, double rho_b,
                                                  double omega, bool upper) {
  prepare(set, rho_a, rho_b);
  sign_only_ = false;  // the full certificate (tests compare it with the LP optimum)
  Certificate c = evaluate_scaled(omega * scale_, upper);
  c.value *= upper ? scale_ : -scale_;
  c.primal *= upper ? scale_ : -scale_;
  return c;
}

OuterSolver::Relaxation OuterSolver::relaxation(const mechanics::OuterSet& set, double rho_a, double rho_b,
                                                double omega, bool upper) {
  prepare(set, rho_a, rho_b);
  build_columns(omega * scale_, upper);
  Relaxation r;
  const double sign = upper ? 1.0 : -1.0;
  for (const Column& c : columns_) {
    // Frame a back to the body: u = R_a^T x.
    const double ux = ca_ * c.x + sa_ * c.y, uy = -sa_ * c.x + ca_ * c.y;
    r.position.push_back(set.contact + mechanics::Vec2(ux, uy) * scale_);
    r.value_a.push_back(sign * c.va * scale_);
    r.value_b.push_back(sign * c.vb * scale_);
    r.leaf.push_back(c.leaf);
    r.group.push_back(c.cell);
    r.column_cap.push_back(c.cap);
  }
  r.group_cap = group_caps_;
  r.cop = set.cop;
  return r;
}

double OuterSolver::search(bool upper, double start, int& evaluations, BoundStatus& status, std::string& message) {
  const double dir = upper ? 1.0 : -1.0;
  const double tol = options_.tolerance * scale_;
  const int first_evaluation = evaluations;  // max_evaluations counts per end
  bool empty = false;
  // f < 0 proves the end (see 1 and 3 in the header); NaN = no certificate.
  auto f = [&](double w) {
    ++evaluations;
    const Certificate c = evaluate_scaled(w, upper);
    empty = empty || c.empty;
    return c.ok ? search_value(c) : std::numeric_limits<double>::quiet_NaN();
  };
  double step = std::max({4.0 * tol, 1e-3 * std::abs(start), 1e-4});
  double u = start, fu = f(u);  // unproven side
  double p = start, fp = fu;    // proven side
  if (empty) {
    status = BoundStatus::InfeasibleClass;
    message = "the continuum class is empty (relaxed LP infeasible)";
    return 0.0;
  }
  bool found = fp < 0.0;
  if (found) {  // proven at the start: walk inwards to an unproven point
    for (int k = 0; k < options_.max_expansions; ++k, step *= 4.0) {
      u = p - dir * step;
      fu = f(u);
      if (!(fu < 0.0)) break;
      p = u;
      fp = fu;
    }
    if (fu < 0.0) return p;
  } else {
    for (int k = 0; k < options_.max_expansions && !found; ++k, step *= 4.0) {
      p = u + dir * step;
      fp = f(p);
      if (fp < 0.0) found = true;
      else {
        u = p;
        fu = fp;
      }
    }
    if (!found) {
      status = BoundStatus::Failed;
      message = std::string("outer ") + (upper ? "upper" : "lower") + " end: no certified omega within " +
                std::to_string(options_.max_expansions) + " expansions";
      return 0.0;
    }
  }
  return illinois(f, u, fu, p, fp, tol, options_.max_evaluations - (evaluations - first_evaluation));
}

OuterResult OuterSolver::solve(const mechanics::OuterSet& set, double rho_a, double rho_b, double lo_start,
                               double hi_start) {
  OuterResult r;
  if (!(std::isfinite(lo_start) && std::isfinite(hi_start) && lo_start <= hi_start))
    throw std::invalid_argument("OuterSolver: need finite lo_start <= hi_start");
  prepare(set, rho_a, rho_b);
  sign_only_ = set.capped();  // measured: halves the fraction class's time, costs the others 10%
  const double hi = search(true, hi_start * scale_, r.evaluations, r.status, r.message);
  const double lo = r.status == BoundStatus::Ok ? search(false, lo_start * scale_, r.evaluations, r.status, r.message)
                                                : 0.0;
  if (r.status != BoundStatus::Ok) return r;
  r.leaves = leaves_;
  if (lo > hi) {
    // Every omega above lo and every omega below hi is proven infeasible, so
    // all are: the continuum class has no distribution with this CoP (the
    // per-column-capped relaxation that decides emptiness directly can miss
    // it; the certificates cannot).
    r.status = BoundStatus::InfeasibleClass;
    r.message = "the certificates exclude every omega: the continuum class is empty at this CoP";
    return r;
  }
  r.outer_hi = hi / scale_;
  r.outer_lo = lo / scale_;
  return r;
}

double OuterSolver::search_sine(bool upper, double numax, int& evaluations, BoundStatus& status,
                                std::string& message) {
  const double tol = options_.tolerance * scale_;
  const int first_evaluation = evaluations;
  bool empty = false;
  auto f = [&](double nu) {
    ++evaluations;
    const Certificate c = evaluate_sine(nu, upper);
    empty = empty || c.empty;
    return c.ok ? search_value(c) : std::numeric_limits<double>::quiet_NaN();
  };
  double u = 0.0, fu = 0.0, p = 0.0, fp = 0.0;  // unproven and proven sides
  if (upper) {
    p = 0.0;
    fp = f(p);
    if (!empty && !(fp < 0.0)) {
      status = BoundStatus::Failed;
      message = "outer sine cell: the upper side is not proven at nu = 0";
      return 0.0;
    }
    if (!empty) {
      u = -numax;
      fu = f(u);
      if (fu < 0.0) return u;  // proven on the whole bracket
    }
  } else {
    u = 0.0;
    fu = f(u);
    if (!empty) {
      // The most negative nu where every evaluation is valid (or the bracket).
      p = -std::min(numax, kSineSafeSpeed / std::max(sine_s_ * sine_rmax_, 1e-300));
      fp = f(p);
      if (!(fp < 0.0)) return -numax;  // not provable: the bisector bracket bounds it
    }
  }
  if (empty) {
    status = BoundStatus::InfeasibleClass;
    message = "the continuum class is empty (relaxed LP infeasible)";
    return 0.0;
  }
  return illinois(f, u, fu, p, fp, tol, options_.max_evaluations - (evaluations - first_evaluation));
}

OuterSolver::SineResult OuterSolver::solve_sine(const mechanics::OuterSet& set, double rho_a, double rho_b,
                                                double max_speed) {
  if (!(rho_b > rho_a) || !(rho_b - rho_a < 0.5 * kPi))
    throw std::invalid_argument("OuterSolver::solve_sine: need rho_a < rho_b < rho_a + pi/2");
  SineResult r;
  const double s_a = std::sin(rho_a), s_b = std::sin(rho_b);
  if (s_a * s_b < 0.0) return r;  // a zero of sin inside the cell
  prepare(set, rho_a, rho_b);
  // The range of sin on the cell; S >= |sin| there.
  mechanics::sin_range(rho_a, rho_b, sine_slo_, sine_shi_);
  const double S = std::max(std::abs(sine_slo_), std::abs(sine_shi_)) * (1.0 + 1e-15);
  const double d = (set.cop - set.contact).norm() / scale_;
  double r_max = 0.0;
  for (const auto& v : hull_) r_max = std::max(r_max, v.norm());
  r.speed = kInf;
  if (!(d > 0.0)) return r;
  const double numax = 2.0 / d * (1.0 + 1e-15);  // the bisector bracket, rounded outwards
  r.speed = numax * S * r_max * (1.0 + 1e-12);
  if (!(r.speed < max_speed)) return r;
  r.applicable = true;
  sign_only_ = set.capped();
  sine_s_ = S;
  sine_d_ = d;
  sine_rmax_ = r_max;
  const double hi = search_sine(true, numax, r.evaluations, r.status, r.message);
  const double lo = r.status == BoundStatus::Ok ? search_sine(false, numax, r.evaluations, r.status, r.message) : 0.0;
  if (r.status != BoundStatus::Ok) return r;
  if (lo > hi) {
    r.status = BoundStatus::InfeasibleClass;
    r.message = "the certificates exclude every nu: the continuum class is empty at this CoP";
    return r;
  }
  r.nu_hi = hi / scale_;
  r.nu_lo = lo / scale_;
  return r;
}

}  // namespace pullbounds::solve
