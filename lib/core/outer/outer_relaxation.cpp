#include "outer/outer_relaxation.h"
#include "geometry/outward_rounding.h"
#include "outer/outer_detail.h"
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

// The outer solver's relaxation: the region's cells refined into leaves near the COR, and their LP
// columns (outer/outer_solver.h has the mathematics, outer/outer_relaxation.h the contract).
namespace pullbounds::solve {
using namespace outer_detail;

void OuterRelaxation::prepare(const mechanics::OuterSet& set, double rho_a, double rho_b, double refine_share,
                              int max_refine_depth) {
  if (!(rho_b >= rho_a) || !(rho_b - rho_a < 0.5 * kPi))
    throw std::invalid_argument("OuterSolver: need rho_a <= rho_b < rho_a + pi/2");
  if (set.size() == 0) throw std::invalid_argument("OuterSolver: the outer set has no cells");
  if (set_ != &set) paths_[0].clear(), paths_[1].clear();  // paths name cells of one set
  set_ = &set;
  max_refine_depth_ = max_refine_depth;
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
    full_[i] = e - b == 4 && size.x() >= geometry::down(hs, geometry::kSums) && size.y() >= geometry::down(hs, geometry::kSums);
  }
  const mechanics::Vec2 c = fa.to_frame(set.cop) / scale_;
  copx_ = c.x();
  copy_ = c.y();
  // Scaled leaf area -> cap: area * L^2 / (f area(R)).
  leaf_cap_per_area_ = set.capped() ? scale_ * scale_ / (set.bound_class.fraction * set.region_area) : kInf;
  tau_ = refine_share * (kFarSpatial * hs * hs + kFarRho * width_ * width_);
  nodes_.clear();  // build_columns() builds them for this rho cell (sine cells never need them)
  cache_w_ = std::numeric_limits<double>::quiet_NaN();  // the column cache names these nodes
  node_sites_.clear();
  pinned_offsets_.clear();
}

OuterRelaxation::SineCell OuterRelaxation::sine_cell(double rho_a, double rho_b) {
  SineCell c;
  // The range of sin on the cell; S >= |sin| there.
  mechanics::sin_range(rho_a, rho_b, c.s_lo, c.s_hi);
  c.S = geometry::up(std::max(std::abs(c.s_lo), std::abs(c.s_hi)), geometry::kFewOps);
  c.d = (set_->cop - set_->contact).norm() / scale_;
  for (const auto& v : hull_) c.r_max = std::max(c.r_max, v.norm());
  sine_ = c;
  return c;
}

OuterRelaxation::LeafGeometry OuterRelaxation::leaf_geometry(const std::vector<mechanics::Vec2>& poly, double side,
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
  g.hd = geometry::up(std::sqrt(hd2), geometry::kFewOps);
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

void OuterRelaxation::add_node(std::vector<mechanics::Vec2> poly, const mechanics::Vec2& square, double side, bool full,
                               int parent) {
  Node node;
  node.parent = parent;
  if (poly.size() >= 3) node.g = leaf_geometry(poly, side, full);
  node.poly = std::move(poly);
  node.square = square;
  node.side = side;
  node.full = full;
  nodes_.push_back(std::move(node));
}

void OuterRelaxation::split(int node) {
  if (nodes_[static_cast<size_t>(node)].child >= 0) return;
  const Node& nd = nodes_[static_cast<size_t>(node)];
  const mechanics::Vec2 square = nd.square;
  const double side = nd.side;
  const bool full = nd.full;
  const std::vector<mechanics::Vec2> poly = nd.poly;  // nodes_ grows below
  nodes_[static_cast<size_t>(node)].child = static_cast<int>(nodes_.size());
  const double q = 0.25 * side;
  for (int k = 0; k < 4; ++k) {
    const mechanics::Vec2 child(square.x() + ((k & 1) ? q : -q), square.y() + ((k & 2) ? q : -q));
    if (full)
      add_node({{child.x() - q, child.y() - q}, {child.x() + q, child.y() - q}, {child.x() + q, child.y() + q},
                {child.x() - q, child.y() + q}},
               child, 0.5 * side, true, node);
    else
      add_node(mechanics::square_clip(poly, child, 0.5 * side), child, 0.5 * side, false, node);
  }
}

bool OuterRelaxation::open_leaf(int leaf, BoundSide bound) {
  const size_t l = static_cast<size_t>(leaf);
  Node& nd = nodes_[static_cast<size_t>(leaf_node_[l])];
  char& open = nd.open[bound == BoundSide::Upper ? 1 : 0];
  if (!leaf_splits_[l] || open) return false;
  open = 1;
  return true;
}

void OuterRelaxation::keep_paths_to(const std::vector<int>& leaves, BoundSide bound) {
  std::vector<Path>& paths = paths_[bound == BoundSide::Upper ? 1 : 0];
  paths.clear();
  for (int leaf : leaves) {
    int node = leaf_node_[static_cast<size_t>(leaf)];
    Path path{0, 0, 0u};
    while (nodes_[static_cast<size_t>(node)].parent >= 0) {
      const int parent = nodes_[static_cast<size_t>(node)].parent;
      path.code = (path.code << 2) | static_cast<unsigned>(node - nodes_[static_cast<size_t>(parent)].child);
      ++path.depth;
      node = parent;
    }
    path.cell = node;
    if (path.depth > 0) paths.push_back(path);
  }
}

void OuterRelaxation::build_roots() {
  const double hs = set_->side / scale_;
  const size_t n = set_->size();
  nodes_.reserve(4 * n);
  for (size_t i = 0; i < n; ++i)
    add_node({hull_.begin() + static_cast<long>(set_->hull_offsets[i]),
              hull_.begin() + static_cast<long>(set_->hull_offsets[i + 1])},
             square_[i], hs, full_[i] != 0, -1);
  // The nodes above the leaves that decided the last rho cell's
  // certificates are opened again (the root digit is the last one in code).
  for (int s = 0; s < 2; ++s)
    for (const Path& path : paths_[s]) {
      if (path.cell < 0 || static_cast<size_t>(path.cell) >= n) continue;
      int node = path.cell;
      for (int d = path.depth - 1; d >= 0; --d) {
        nodes_[static_cast<size_t>(node)].open[s] = 1;
        split(node);
        node = nodes_[static_cast<size_t>(node)].child + static_cast<int>((path.code >> (2 * d)) & 3u);
        if (nodes_[static_cast<size_t>(node)].poly.size() < 3) break;
      }
    }
}

void OuterRelaxation::refine_children(int cell, int node, int depth, double w, BoundSide bound, bool guided) {
  split(node);
  const int first = nodes_[static_cast<size_t>(node)].child;
  for (int k = 0; k < 4; ++k)
    if (nodes_[static_cast<size_t>(first + k)].poly.size() >= 3) refine(cell, first + k, depth + 1, w, bound, guided);
}

void OuterRelaxation::refine(int cell, int node, int depth, double w, BoundSide bound, bool guided) {
  const bool upper = bound == BoundSide::Upper;
  // A guided build at the omega and side of the last one: what this node
  // decided then (split or not; a leaf's columns) holds again.
  if (caching_ && nodes_[static_cast<size_t>(node)].cache_epoch == cache_epoch_) {
    const Node& cached = nodes_[static_cast<size_t>(node)];
    if (cached.cache_splits && cached.open[upper ? 1 : 0]) {
      refine_children(cell, node, depth, w, bound, guided);
      return;
    }
    if (cached.cache_begin >= 0) {
      leaf_node_.push_back(node);
      leaf_splits_.push_back(cached.cache_splits);
      ++leaves_;
      const size_t b = static_cast<size_t>(cached.cache_begin), n = static_cast<size_t>(cached.cache_count);
      const size_t at = columns_.size();
      const long lb = static_cast<long>(b), le = static_cast<long>(b + n);
      columns_.insert(columns_.end(), cache_columns_.begin() + lb, cache_columns_.begin() + le);
      values_a_.insert(values_a_.end(), cache_values_a_.begin() + lb, cache_values_a_.begin() + le);
      values_b_.insert(values_b_.end(), cache_values_b_.begin() + lb, cache_values_b_.begin() + le);
      for (size_t k = at; k < at + n; ++k) columns_[k].leaf = leaves_ - 1;
      return;
    }
  }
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
  // A leaf far from the COR (relative to its size and sweep) takes the first
  // order without its zeroth-order bound (outer_solver.h, 2).
  const bool far = std::isfinite(e_first) && d_min > kFarLeaf * (hd + rc * width_);
  const mechanics::MomentRange range =
      far ? mechanics::MomentRange{-kInf, kInf} : mechanics::box_moment_range(box, w, g.box_reach, d_min);
  const double error = std::min(std::isfinite(e_first) ? e_first : kInf, range.hi - range.lo);
  // Over a rho cell a leaf smaller than a quarter of its own sweep (r w) gains
  // nothing by splitting: both bounds are then set by the sweep.
  const bool swept_out = width_ > 0.0 && 8.0 * hd < rc * width_;
  const bool splits = depth < max_refine_depth_ && error * weight > tau_ && !swept_out;
  if (caching_) {
    Node& mark = nodes_[static_cast<size_t>(node)];
    mark.cache_epoch = cache_epoch_;
    mark.cache_splits = splits;
    mark.cache_begin = -1;
  }
  if (splits && (!guided || nd.open[upper ? 1 : 0])) {
    refine_children(cell, node, depth, w, bound, guided);
    return;
  }
  leaf_node_.push_back(node);
  leaf_splits_.push_back(splits);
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
    affine_pinned_.push_back(full ? 1 : 0);  // both forms below are affine in the site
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
  const bool pinned = set_->capped() && full;
  NodeSite pinned_sites[9];
  if (pinned) {  // the same offsets for every square of this depth (pinned_offsets_)
    if (pinned_offsets_.size() <= static_cast<size_t>(depth)) pinned_offsets_.resize(static_cast<size_t>(depth) + 1);
    PinnedOffsets& t = pinned_offsets_[static_cast<size_t>(depth)];
    if (!t.ready) {
      make_sites(nd.poly, ux, uy, side, true, 1.0);
      for (size_t k = 0; k < 9; ++k) {
        const Site& st = sites_[k];
        t.oxa[k] = ca_ * st.dx - sa_ * st.dy;
        t.oya[k] = sa_ * st.dx + ca_ * st.dy;
        t.oxb[k] = cb_ * st.dx - sb_ * st.dy;
        t.oyb[k] = sb_ * st.dx + cb_ * st.dy;
        t.cap[k] = st.cap;
      }
      t.ready = true;
    }
    for (size_t k = 0; k < 9; ++k)
      pinned_sites[k] = {cxa + t.oxa[k], cya + t.oya[k], t.oxa[k], t.oya[k], t.oxb[k], t.oyb[k], t.cap[k]};
  } else if (nd.sites < 0) {  // the sites in both frames, once per rho cell
    make_sites(nd.poly, ux, uy, side, false, 1.0);
    Node& leaf = nodes_[static_cast<size_t>(node)];
    leaf.sites = static_cast<int>(node_sites_.size());
    leaf.site_count = static_cast<int>(sites_.size());
    for (const Site& st : sites_) {
      const double oxa = ca_ * st.dx - sa_ * st.dy, oya = sa_ * st.dx + ca_ * st.dy;
      const double oxb = cb_ * st.dx - sb_ * st.dy, oyb = sb_ * st.dx + cb_ * st.dy;
      node_sites_.push_back({cxa + oxa, cya + oya, oxa, oya, oxb, oyb, st.cap});
    }
  }
  const NodeSite* sites = pinned ? pinned_sites : node_sites_.data() + nd.sites;
  const size_t count = pinned ? 9 : static_cast<size_t>(nd.site_count);
  bool first = std::isfinite(e_first);
  const double sign = upper ? 1.0 : -1.0;
  const size_t begin = columns_.size();
  if (first) {
    const mechanics::MomentGradient ga = mechanics::moment_gradient(cxa, cya, w);
    const mechanics::MomentGradient gb = mechanics::moment_gradient(cxb, cyb, w);
    double worst = upper ? -kInf : kInf;
    columns_.resize(begin + count);  // written in place (push_back was not inlined here)
    values_a_.resize(begin + count);
    values_b_.resize(begin + count);
    OuterColumn* out = columns_.data() + begin;
    double* out_a = values_a_.data() + begin;
    double* out_b = values_b_.data() + begin;
    for (size_t k = 0; k < count; ++k) {
      const NodeSite& st = sites[k];
      const double va = ga.g + ga.gx * st.oxa + ga.gy * st.oya + sign * e_first;
      const double vb = gb.g + gb.gx * st.oxb + gb.gy * st.oyb + sign * e_first;
      worst = upper ? std::max({worst, va, vb}) : std::min({worst, va, vb});
      *out++ = OuterColumn{st.x, st.y, st.cap * cap, leaves_ - 1, group};
      *out_a++ = sign * va;
      *out_b++ = sign * vb;
    }
    // Keep the tighter of the two valid forms (one form for both ends).
    if (upper ? worst > range.hi : worst < range.lo) first = false;
  }
  if (!first) {
    const double v = upper ? range.hi : range.lo;
    columns_.resize(begin + count);
    values_a_.resize(begin + count);
    values_b_.resize(begin + count);
    OuterColumn* out = columns_.data() + begin;
    for (size_t k = 0; k < count; ++k) {
      *out++ = OuterColumn{sites[k].x, sites[k].y, sites[k].cap * cap, leaves_ - 1, group};
      values_a_[begin + k] = values_b_[begin + k] = sign * v;
    }
  }
  if (set_->capped())
    leaf_layout_.push_back({static_cast<int>(begin), static_cast<int>(count), cell, cap, columns_[begin].cap});
  if (caching_) {
    Node& mark = nodes_[static_cast<size_t>(node)];
    mark.cache_begin = static_cast<int>(cache_columns_.size());
    mark.cache_count = static_cast<int>(count);
    cache_columns_.insert(cache_columns_.end(), columns_.begin() + static_cast<long>(begin), columns_.end());
    cache_values_a_.insert(cache_values_a_.end(), values_a_.begin() + static_cast<long>(begin), values_a_.end());
    cache_values_b_.insert(cache_values_b_.end(), values_b_.begin() + static_cast<long>(begin), values_b_.end());
  }
}

void OuterRelaxation::make_sites(const std::vector<mechanics::Vec2>& poly, double ux, double uy, double side, bool pinned,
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

void OuterRelaxation::build_columns(double w, BoundSide bound, bool guided) {
  columns_.clear();
  values_a_.clear();
  values_b_.clear();
  group_caps_.clear();
  affine_pinned_.clear();
  leaf_layout_.clear();
  sine_build_ = false;
  leaves_ = 0;
  leaf_node_.clear();
  leaf_splits_.clear();
  const size_t n = set_->size();
  if (nodes_.empty()) build_roots();  // the cells; their children follow on demand (see Node)
  // Uncapped guided builds keep what each node decided at this omega and
  // side (groups are the region cells, so a leaf's columns are the same in
  // any build); a new omega or side, or a new rho cell, starts afresh.
  caching_ = guided && !set_->capped();
  if (caching_ && !(w == cache_w_ && bound == cache_side_)) {
    ++cache_epoch_;
    cache_columns_.clear();
    cache_values_a_.clear();
    cache_values_b_.clear();
    cache_w_ = w;
    cache_side_ = bound;
  }
  for (size_t i = 0; i < n; ++i)
    refine(static_cast<int>(i), static_cast<int>(i), 0, w, bound, guided);
  if (!set_->capped()) group_caps_.assign(set_->size(), kInf);
}

void OuterRelaxation::build_sine_columns(double nu, BoundSide bound) {
  const bool upper = bound == BoundSide::Upper;
  // 6 in the header; leaves are the cells themselves (no refinement: the COR
  // is beyond the region on the whole cell).
  columns_.clear();
  group_caps_.clear();
  values_a_.clear();
  values_b_.clear();
  affine_pinned_.clear();  // below: the lower side's pinned squares (the upper's x2^2 is not affine)
  leaf_layout_.clear();
  sine_build_ = true;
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
    const double r_leaf = geometry::up(std::sqrt(r2), geometry::kFewOps);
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
    const double om_a = nu * sine_.s_lo, om_b = nu * sine_.s_hi;
    const double a_min = std::min({om_a * x1lo, om_a * x1hi, om_b * x1lo, om_b * x1hi});
    const double a_max = std::max({om_a * x1lo, om_a * x1hi, om_b * x1lo, om_b * x1hi});
    const double b_max = std::max(om_a * om_a, om_b * om_b) * r2;
    if (!(1.0 + 2.0 * a_min >= kSineMinQ)) sine_valid_ = false;  // no certificate at this nu
    const double f3 = upper ? geometry::up(sine_integral(2.0 * a_min), geometry::kLibm)
                            : geometry::down(sine_integral(2.0 * a_max + b_max), geometry::kLibm);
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
    // Lower side: one round-off allowance per leaf, at a bound on |la| over
    // its sites (|x2| <= r_leaf), so that the values stay affine in the site.
    const double la_max = u * f3 * (2.0 * std::abs(aa) * r_leaf + aa * aa + lift);
    const double lb_max = u * f3 * (2.0 * std::abs(ab) * r_leaf + ab * ab + lift);
    if (capped) affine_pinned_.push_back(pinned && !upper ? 1 : 0);
    ++leaves_;
    for (const Site& st : sites_) {
      const double px = ux + st.dx, py = uy + st.dy;
      const double x2a = sa_ * px + ca_ * py, x2b = sb_ * px + cb_ * py;
      double va, vb;
      if (upper) {
        va = u * f3 * (x2a * x2a + lift);
        vb = u * f3 * (x2b * x2b + lift);
        va += kOuterRoundoff * (1.0 + va) - sine_.d;
        vb += kOuterRoundoff * (1.0 + vb) - sine_.d;
      } else {
        const double la = u * f3 * (2.0 * aa * x2a - aa * aa - lift);
        const double lb = u * f3 * (2.0 * ab * x2b - ab * ab - lift);
        va = -la + kOuterRoundoff * (1.0 + la_max) + sine_.d;
        vb = -lb + kOuterRoundoff * (1.0 + lb_max) + sine_.d;
      }
      columns_.push_back(OuterColumn{ca_ * px - sa_ * py, x2a, st.cap, leaves_ - 1, group});
      values_a_.push_back(va);
      values_b_.push_back(vb);
    }
    if (capped) {
      const size_t begin = columns_.size() - sites_.size();
      leaf_layout_.push_back({static_cast<int>(begin), static_cast<int>(sites_.size()), static_cast<int>(i), cap,
                              columns_[begin].cap});
    }
  }
  if (!capped) group_caps_.assign(set_->size(), kInf);
}

}  // namespace pullbounds::solve
