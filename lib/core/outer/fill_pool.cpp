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

void FillPool::carry(const std::vector<OuterColumn>& columns, const std::vector<double>& group_caps, size_t cells) {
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
  std::vector<ColumnLayout>& known = layout_;
  auto same = [](const OuterColumn& p, const ColumnLayout& q) { return p.cap == q.cap && p.cell == q.group; };
  if (std::equal(columns.begin(), columns.end(), known.begin(), known.end(), same)) return;
  const size_t n = cells;
  auto cell_begins = [n](const auto& cols, std::vector<int>& begin) {
    begin.assign(n + 1, static_cast<int>(cols.size()));
    for (size_t k = cols.size(); k-- > 0;) begin[static_cast<size_t>(cols[k].region_cell)] = static_cast<int>(k);
    for (size_t i = n; i-- > 0;) begin[i] = std::min(begin[i], begin[i + 1]);
  };
  const bool carry = !known.empty() && (!fills_[0].empty() || !fills_[1].empty());
  if (carry) {
    cell_begins(known, old_begin_);
    cell_begins(columns, new_begin_);
    // carry_map_[old column]: its new column, or -1 - cell when the cell changed.
    carry_map_.assign(known.size(), 0);
    spread_.clear();
    spread_begin_.assign(n + 1, 0);
    for (size_t i = 0; i < n; ++i) {
      const int ob = old_begin_[i], oe = old_begin_[i + 1], nb = new_begin_[i], ne = new_begin_[i + 1];
      bool kept = oe - ob == ne - nb;
      for (int j = 0; kept && j < oe - ob; ++j) {
        const ColumnLayout& p = known[static_cast<size_t>(ob + j)];
        const OuterColumn& q = columns[static_cast<size_t>(nb + j)];
        kept = p.cap == q.cap &&
               p.group - known[static_cast<size_t>(ob)].group == q.cell - columns[static_cast<size_t>(nb)].cell;
      }
      for (int j = ob; j < oe; ++j) carry_map_[static_cast<size_t>(j)] = kept ? nb + (j - ob) : -1 - static_cast<int>(i);
      // A changed cell's shares, once for every fill: per new group, its
      // first column with the group's whole cap and cap / (the cell's caps).
      spread_begin_[i] = static_cast<int>(spread_.size());
      if (kept || ob == oe) continue;
      double caps = 0.0;
      for (int k = nb; k < ne; ++k)
        if (k == nb || columns[static_cast<size_t>(k)].cell != columns[static_cast<size_t>(k - 1)].cell)
          caps += group_caps[static_cast<size_t>(columns[static_cast<size_t>(k)].cell)];
      if (!(caps > 0.0)) continue;  // no leaves now: a fill with mass here is dropped below
      int group = -1;  // the last group given its share
      for (int k = nb; k < ne; ++k) {
        const OuterColumn& c = columns[static_cast<size_t>(k)];
        const double cap = group_caps[static_cast<size_t>(c.cell)];
        if (c.cell != group && c.cap == cap) {
          spread_.push_back({k, cap / caps});
          group = c.cell;
        }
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
  known.resize(columns.size());
  for (size_t k = 0; k < columns.size(); ++k) known[k] = {columns[k].cap, columns[k].cell, columns[k].region_cell};
}

}  // namespace pullbounds::solve
