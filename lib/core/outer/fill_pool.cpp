#include "outer/fill_pool.h"

#include <algorithm>

namespace pullbounds::solve {

void compact(Fill& f, size_t columns, std::vector<double>& dense) {
  // One entry per column (price() records each piece's two ends; most
  // cancel), in the order the columns were first met.
  dense.resize(columns, 0.0);
  std::vector<std::pair<int, double>> out;
  for (const auto& [k, w] : f.weights) {
    double& d = dense[static_cast<size_t>(k)];
    if (d == 0.0) out.emplace_back(k, 0.0);
    d += w;
  }
  size_t n = 0;
  for (auto& [k, w] : out) {
    w = dense[static_cast<size_t>(k)];
    dense[static_cast<size_t>(k)] = 0.0;
    if (w != 0.0) out[n++] = {k, w};
  }
  out.resize(n);
  f.weights.swap(out);
}

void FillPool::carry(const std::vector<LeafLayout>& leaves, size_t columns, size_t cells) {
  // A fill is a point w of {w >= 0, sum w = 1, sum_{k in G} w_k / u_k <= 1}:
  // only the columns' caps and groups decide whether it is one (the CoP and
  // the value are recomputed from the weights by capped_certificate()), and
  // a leaf's caps follow from its LeafLayout (outer_column.h; its group is
  // the leaf). A cell whose leaves have the same shapes as before keeps its
  // weights; in a cell refined otherwise the fill's mass q_i of the cell is
  // spread over the new leaves in proportion to their caps (the caps sum to
  // the cell's area / (f area(R)) >= q_i either way), each share on the
  // leaf's column with the group's whole cap (a pinned square's centre, a
  // polygon's first vertex). Any feasible points serve (they only start the
  // master; its value is attained by them, the certificates come from price()).
  std::vector<LeafLayout>& known = layout_;
  auto same = [](const LeafLayout& p, const LeafLayout& q) { return p.same_shape(q); };
  if (std::equal(leaves.begin(), leaves.end(), known.begin(), known.end(), same)) return;
  const size_t n = cells;
  // Per region cell, its first leaf (leaves come in cell order).
  auto cell_begins = [n](const std::vector<LeafLayout>& ls, std::vector<int>& begin) {
    begin.assign(n + 1, static_cast<int>(ls.size()));
    for (size_t l = ls.size(); l-- > 0;) begin[static_cast<size_t>(ls[l].region_cell)] = static_cast<int>(l);
    for (size_t i = n; i-- > 0;) begin[i] = std::min(begin[i], begin[i + 1]);
  };
  const bool carry = !known.empty() && (!fills_[0].empty() || !fills_[1].empty());
  if (carry) {
    cell_begins(known, old_begin_);
    cell_begins(leaves, new_begin_);
    auto column_of = [](const std::vector<LeafLayout>& ls, int leaf, size_t total) {
      return leaf < static_cast<int>(ls.size()) ? ls[static_cast<size_t>(leaf)].begin : static_cast<int>(total);
    };
    // carry_map_[old column]: its new column, or -1 - cell when the cell changed.
    carry_map_.assign(known_columns_, 0);
    spread_.clear();
    spread_begin_.assign(n + 1, 0);
    for (size_t i = 0; i < n; ++i) {
      const int ob = old_begin_[i], oe = old_begin_[i + 1], nb = new_begin_[i], ne = new_begin_[i + 1];
      bool kept = oe - ob == ne - nb;
      for (int j = 0; kept && j < oe - ob; ++j)
        kept = known[static_cast<size_t>(ob + j)].same_shape(leaves[static_cast<size_t>(nb + j)]);
      const int ocb = column_of(known, ob, known_columns_), oce = column_of(known, oe, known_columns_);
      const int ncb = column_of(leaves, nb, columns);
      for (int j = ocb; j < oce; ++j) carry_map_[static_cast<size_t>(j)] = kept ? ncb + (j - ocb) : -1 - static_cast<int>(i);
      // A changed cell's shares, once for every fill: per new leaf, its
      // column with the group's whole cap, and cap / (the cell's caps).
      spread_begin_[i] = static_cast<int>(spread_.size());
      if (kept || ob == oe) continue;
      double caps = 0.0;
      for (int l = nb; l < ne; ++l) caps += leaves[static_cast<size_t>(l)].group_cap;
      if (!(caps > 0.0)) continue;  // no leaves now: a fill with mass here is dropped below
      for (int l = nb; l < ne; ++l) {
        const LeafLayout& leaf = leaves[static_cast<size_t>(l)];
        spread_.push_back({leaf.whole_cap_column(), leaf.group_cap / caps});
      }
    }
    spread_begin_[n] = static_cast<int>(spread_.size());
    carry_mass_.assign(n, 0.0);
    std::vector<int> touched;
    for (std::vector<Fill>& pool : fills_) {
      std::vector<Fill> carried;
      for (Fill& f : pool) {
        Fill g;
        g.weights.reserve(f.weights.size() + 16);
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
      pool.swap(carried);
    }
  } else {
    fills_[0].clear();
    fills_[1].clear();
  }
  known = leaves;
  known_columns_ = columns;
}

}  // namespace pullbounds::solve
