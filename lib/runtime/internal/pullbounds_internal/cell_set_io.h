#pragma once
// The one codec of certified cells and statuses (pullbounds/cell_set.h,
// tables/SCHEMA.md): the table writer and the sweep file write through it,
// the table reader and the sweep reader read through it. Reading refuses,
// with a TableError naming the dataset and the rule: a grid of fewer than two
// nodes or one that does not increase strictly, certificates of the wrong
// shape or not finite, a kind or status that is not one of the enum's values
// (any other integer, also one that does not fit 32 bits), lengths that
// disagree.

#include "pullbounds/cell_set.h"
#include "pullbounds_internal/h5io.h"

#include <vector>

namespace pullbounds::h5 {

// The dataset names of one set of cells in a group.
struct CellSetNames {
  const char *rho, *upper, *lower, *kind, *status;
};
extern const CellSetNames kInnerCellNames;  // rho_cells, cell_upper, ... (schema 2.0)
extern const CellSetNames kOuterCellNames;  // outer_rho_cells, outer_upper, ... (schema 2.2)

void write_cell_set(const Node& node, const CellSetNames& names, const CellSet& cells);
CellSet read_cell_set(const Node& node, const CellSetNames& names);

void write_statuses(const Node& node, const char* name, const std::vector<BoundStatus>& status);
// Of length `expected` (0 = any).
std::vector<BoundStatus> read_statuses(const Node& node, const char* name, size_t expected = 0);

// Finite doubles of shape (rows,) when cols == 0, else (rows, cols); rows 0 = any.
std::vector<double> read_finite_doubles(const Node& node, const std::string& name, size_t rows, size_t cols);

}  // namespace pullbounds::h5
