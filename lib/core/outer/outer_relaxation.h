#pragma once
// The outer solver's relaxation (outer_solver.h, 2, 4 and 6): for one rho cell
// [rho_a, rho_b] of an OuterSet, the region's cells refined into leaves near
// the rotation centre (a quadtree per cell, cached for the cell), and their
// LP columns at one (scaled) omega, or the sine cell's columns at one nu.
// Scaled units of FrameProblem: lengths / L, omega * L, L the reach of the
// cell corners from the contact. The certificates over these columns are the
// outer solver's (its pricer and master).
//
// prepare() once per rho cell, then build_columns() / build_sine_columns()
// per evaluation; columns() and group_caps() hold the last build. Not
// thread-safe; owned by one OuterSolver. Deterministic.

#include "mechanics/moment_curvature.h"
#include "outer/outer_cells.h"
#include "outer/outer_column.h"
#include "pullbounds/bound_side.h"

#include <limits>
#include <vector>

namespace pullbounds::solve {

class OuterRelaxation {
 public:
  // The cell [rho_a, rho_b] of `set` (0 <= rho_b - rho_a < pi/2; throws
  // std::invalid_argument otherwise, or for an empty or inconsistent set);
  // leaves are refined while their error estimate exceeds refine_share that
  // of a cell at unit distance, down to max_refine_depth levels.
  void prepare(const mechanics::OuterSet& set, double rho_a, double rho_b, double refine_share, int max_refine_depth);
  // The sine cell of 6 on the prepared cell: the range of sin on it, S >=
  // |sin| there (rounded up), d = |CoP - contact| and r_max, the region's
  // reach from the contact (both scaled).
  struct SineCell {
    double s_lo = 0, s_hi = 0, S = 0, d = 0, r_max = 0;
  };
  SineCell sine_cell(double rho_a, double rho_b);
  const SineCell& sine() const { return sine_; }  // the last sine_cell()

  // Leaves and columns at scaled omega w, for the requested side. Unguided,
  // every node the rule of prepare() allows is split. Guided, only the nodes
  // opened for that side (open_leaf) are: the others are leaves. Any
  // partition gives a valid relaxation; opening only decides where it is tight.
  void build_columns(double w, BoundSide bound, bool guided = false);
  // Guided builds: opens leaf `leaf` of the last build for `bound` (its node
  // splits in the next guided build); false when the rule would not split it
  // there or it is open already.
  bool open_leaf(int leaf, BoundSide bound);
  // The leaves of the last build that decided its certificate: the next rho
  // cell (prepare) opens the nodes above them again.
  void keep_paths_to(const std::vector<int>& leaves, BoundSide bound);
  // Columns of 6 at scaled nu for one side (values include the -d / +d
  // shift), after sine_cell(); sine_valid() false when a leaf fails the
  // validity condition (no certificate at this nu).
  void build_sine_columns(double nu, BoundSide bound);
  bool sine_valid() const { return sine_valid_; }

  const mechanics::OuterSet& set() const { return *set_; }
  const std::vector<OuterColumn>& columns() const { return columns_; }
  // The columns' values at the rho cell's ends a and b (upper: bounds on g;
  // lower: minus lower bounds), one per column.
  const std::vector<double>& values_a() const { return values_a_; }
  const std::vector<double>& values_b() const { return values_b_; }
  const std::vector<double>& group_caps() const { return group_caps_; }  // per column group
  // Capped classes, per column group: 1 when the group is a pinned square
  // (its 9 sites in make_sites' order) whose values are affine in the site
  // (first- and zeroth-order leaves, the lower sine columns; not the upper
  // sine columns, quadratic in x2), which the pricer takes in closed form
  // (knapsack_pricer.h).
  const std::vector<char>& affine_pinned() const { return affine_pinned_; }
  bool sine_build() const { return sine_build_; }  // the last build was build_sine_columns()
  // Capped classes: the last build's leaves, in column order (fill_pool.h).
  const std::vector<LeafLayout>& leaf_layout() const { return leaf_layout_; }
  int leaves() const { return leaves_; }
  double scale() const { return scale_; }  // L, metres
  double width() const { return width_; }  // rho_b - rho_a
  double cop_x() const { return copx_; }   // scaled frame-a CoP
  double cop_y() const { return copy_; }
  double cos_a() const { return ca_; }     // frame a's rotation (body -> frame)
  double sin_a() const { return sa_; }

 private:
  // What a leaf's columns need that does not depend on omega (refine() in the
  // .cpp): linearisation point, circumradius, frame-a and -b centres, the box
  // holding the leaf over the rho cell, and its area (capped classes).
  struct LeafGeometry {
    double ux = 0, uy = 0, hd = 0, cxa = 0, cya = 0, cxb = 0, cyb = 0, rc = 0, area = 0;
    mechanics::Box box{};
    double box_reach = 0;  // mechanics::box_reach(box)
  };
  LeafGeometry leaf_geometry(const std::vector<mechanics::Vec2>& poly, double side, bool full) const;
  // A quadtree node of a cell for the current rho cell: its polygon (body
  // frame relative to the contact, scaled) inside the square (centre, side);
  // `full`: the polygon is that square. Nothing here depends on omega, so
  // the nodes are built on first use and kept until prepare() (the
  // evaluations of one rho cell refine the same cells to similar depths).
  struct Node {
    LeafGeometry g;
    std::vector<mechanics::Vec2> poly;
    mechanics::Vec2 square = mechanics::Vec2::Zero();
    double side = 0.0;
    bool full = false;
    int child = -1;  // the first of its four children in nodes_ (-1: not built yet)
    int parent = -1;
    char open[2] = {0, 0};  // guided builds split it (0 lower, 1 upper)
    int sites = -1;  // its first site in node_sites_ when a leaf (-1: not built yet)
    int site_count = 0;
    // Guided builds (build_columns): what it decided at cache_epoch (the
    // last build's omega and side): whether the rule splits it and, as a
    // leaf, its columns in cache_columns_ (-1: none).
    int cache_epoch = -1;
    bool cache_splits = false;
    int cache_begin = -1, cache_count = 0;
  };
  std::vector<Node> nodes_;  // 0 .. n-1: the cells; then children, four at a time
  // The guided builds' cache (Node::cache_*): valid for one omega and side.
  bool caching_ = false;
  int cache_epoch_ = 0;
  double cache_w_ = std::numeric_limits<double>::quiet_NaN();
  BoundSide cache_side_ = BoundSide::Upper;
  std::vector<OuterColumn> cache_columns_;
  std::vector<double> cache_values_a_, cache_values_b_;
  // A leaf's site (3 of the .cpp's refine) in frame a: position x, y; offset
  // from the linearisation point in frames a and b; mass cap.
  struct NodeSite {
    double x, y, oxa, oya, oxb, oyb, cap;
  };
  std::vector<NodeSite> node_sites_;  // polygons (and uncapped squares)
  // A pinned square's sites (make_sites) are its centre plus offsets that
  // depend only on its side, i.e. its depth: per depth, in frames a and b,
  // with the caps' fractions; built on first use per rho cell.
  struct PinnedOffsets {
    double oxa[9], oya[9], oxb[9], oyb[9], cap[9];
    bool ready = false;
  };
  std::vector<PinnedOffsets> pinned_offsets_;
  // Appends the node of `poly` (polygons with fewer than 3 vertices are kept
  // as empty nodes: the cell's hull misses that quarter, no mass there).
  void add_node(std::vector<mechanics::Vec2> poly, const mechanics::Vec2& square, double side, bool full, int parent);
  // Builds node's four children if they are not built yet.
  void split(int node);
  // The cells as the first n nodes, and the kept paths opened again.
  void build_roots();
  // Node `node` of cell `cell` at depth `depth`: its leaves' columns at scaled
  // omega w (guided: as build_columns).
  void refine(int cell, int node, int depth, double w, BoundSide bound, bool guided);
  // Splits `node` (children built on first use) and refines its non-empty children.
  void refine_children(int cell, int node, int depth, double w, BoundSide bound, bool guided);
  // sites_ of a leaf (3 in the .cpp's refine): pinned square sites or the polygon's vertices.
  void make_sites(const std::vector<mechanics::Vec2>& poly, double ux, double uy, double side, bool pinned, double cap);

  const mechanics::OuterSet* set_ = nullptr;
  double scale_ = 1.0;
  double width_ = 0.0;
  double ca_ = 1, sa_ = 0, cb_ = 1, sb_ = 0;  // frame a and b rotations
  double copx_ = 0, copy_ = 0;
  double tau_ = 0.0;  // refinement threshold (scaled)
  int max_refine_depth_ = 0;
  std::vector<mechanics::Vec2> hull_, square_;  // scaled, body frame relative to the contact
  std::vector<char> full_;
  double leaf_cap_per_area_ = 0.0;
  SineCell sine_;  // the last sine_cell()
  // The last build.
  std::vector<OuterColumn> columns_;
  std::vector<double> values_a_, values_b_;
  std::vector<double> group_caps_;
  std::vector<char> affine_pinned_;
  std::vector<LeafLayout> leaf_layout_;
  bool sine_build_ = false;
  struct Site {
    double dx, dy, cap;
  };
  std::vector<Site> sites_;
  int leaves_ = 0;
  std::vector<int> leaf_node_;     // per leaf of the last build: its node
  std::vector<char> leaf_splits_;  // per leaf: the rule would split it (guided builds did not)
  // Paths kept for the next rho cell, per side: (cell, depth, child digits, 2 bits per level).
  struct Path {
    int cell, depth;
    unsigned code;
  };
  std::vector<Path> paths_[2];
  bool sine_valid_ = true;
};

}  // namespace pullbounds::solve
