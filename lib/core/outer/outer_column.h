#pragma once
// One column of the outer relaxation (outer_solver.h, 2): a site of a leaf
// in the scaled frame-a coordinates, its mass cap, and where it belongs (its
// values at the two ends of the rho cell are kept beside it, in arrays).
// Columns are contiguous per group and per region cell.

namespace pullbounds::solve {

struct OuterColumn {
  // Default construction leaves the fields unset: the relaxation sizes its
  // column array and then writes every entry, and std::vector::resize
  // would otherwise zero tens of thousands of columns per evaluation first.
  OuterColumn() {}  // NOLINT(modernize-use-equals-default): = default would zero them in resize()
  OuterColumn(double x_, double y_, double cap_, int leaf_, int cell_) : x(x_), y(y_), cap(cap_), leaf(leaf_), cell(cell_) {}

  double x, y;  // scaled frame-a position of a site
  double cap;   // mass this column may carry alone (+inf: none); a group's columns share: sum u / cap <= 1
  int leaf;
  int cell;  // column group: its members share the group's cap
  // (32 bytes: the values at the ends are OuterRelaxation::values_a/_b, the
  // arrays the certificates read; the region cell of a leaf is in LeafLayout)
};

// One leaf of a capped build as the fill pools see it (fill_pool.h): its
// columns [begin, begin + count), its region cell, its group's cap and its
// first column's cap. Its columns' caps follow: a pinned square's are
// first_cap = cap / 4 (four corners), 3 cap / 4 (four) and cap (the centre,
// its last column); any other leaf's are all the group's cap.
struct LeafLayout {
  int begin, count, region_cell;
  double group_cap, first_cap;
  bool same_shape(const LeafLayout& o) const {
    return count == o.count && region_cell == o.region_cell && group_cap == o.group_cap && first_cap == o.first_cap;
  }
  // The column that carries the leaf's whole cap alone.
  int whole_cap_column() const { return first_cap == group_cap ? begin : begin + count - 1; }
};

}  // namespace pullbounds::solve
