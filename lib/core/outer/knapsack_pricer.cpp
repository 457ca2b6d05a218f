#include "outer/knapsack_pricer.h"

#include "outer/outer_detail.h"

#include <algorithm>
#include <cmath>

// The outer solver's pricer: the fractional knapsack over the leaves for
// given CoP multipliers (outer/outer_solver.h, 3, has the mathematics).
namespace pullbounds::solve {
using namespace outer_detail;

void KnapsackPricer::set_columns(const std::vector<OuterColumn>& columns, bool capped,
                                 const std::vector<char>& affine_pinned) {
  // Within each group (contiguous), column indices by increasing mass cap,
  // then index: price() walks them instead of sorting on every call
  // (uncapped classes: every cap is +inf, the order is the columns' own).
  capped_ = capped;
  const size_t m = columns.size();
  mass_order_.resize(m);  // filled per group below (pinned squares do not use it)
  group_end_.clear();
  pinned_of_group_.clear();
  pinned_.clear();
  // The columns' positions and caps in that order, contiguous for price()
  // (pinned squares: their own record instead; their entries are unused).
  mo_x_.resize(m);
  mo_y_.resize(m);
  mo_cap_.resize(m);
  for (size_t k0 = 0; k0 < m;) {
    const int group = columns[k0].cell;
    // A pinned square is exactly nine columns of its group.
    const bool pinned = capped && group >= 0 && static_cast<size_t>(group) < affine_pinned.size() &&
                        affine_pinned[static_cast<size_t>(group)] != 0 && k0 + 9 <= m &&
                        columns[k0 + 8].cell == group && (k0 + 9 == m || columns[k0 + 9].cell != group);
    size_t k1 = pinned ? k0 + 9 : k0;
    while (k1 < m && columns[k1].cell == group) ++k1;
    group_end_.push_back(static_cast<int>(k1));
    if (pinned) {  // the sites in make_sites' order (by increasing cap already)
      const OuterColumn* c = columns.data() + k0;
      pinned_of_group_.push_back(static_cast<int>(pinned_.size()));
      pinned_.push_back({c[8].x, c[8].y, 0.5 * (c[1].x - c[0].x), 0.5 * (c[1].y - c[0].y), 0.5 * (c[2].x - c[0].x),
                         0.5 * (c[2].y - c[0].y), 0.0, 0.0, 0.0, c[8].cap, group, static_cast<int>(k0)});
      k0 = k1;
      continue;
    }
    pinned_of_group_.push_back(-1);
    for (size_t k = k0; k < k1; ++k) mass_order_[k] = static_cast<int>(k);
    // make_sites() emits the sites by increasing cap already (polygons: one
    // cap), so the sort is normally skipped.
    auto by_mass = [&columns](int a, int b) {
      const double ma = columns[static_cast<size_t>(a)].cap, mb = columns[static_cast<size_t>(b)].cap;
      return ma != mb ? ma < mb : a < b;
    };
    const auto first = mass_order_.begin() + static_cast<long>(k0), last = mass_order_.begin() + static_cast<long>(k1);
    if (capped && !std::is_sorted(first, last, by_mass)) std::sort(first, last, by_mass);
    for (size_t i = k0; i < k1; ++i) {
      const OuterColumn& c = columns[static_cast<size_t>(mass_order_[i])];
      mo_x_[i] = c.x;
      mo_y_[i] = c.y;
      mo_cap_[i] = c.cap;
    }
    k0 = k1;
  }
}

void KnapsackPricer::set_values(const std::vector<double>& v) {
  mo_v_.resize(v.size());
  size_t k0 = 0;
  for (size_t g = 0; g < group_end_.size(); ++g) {
    const size_t k1 = static_cast<size_t>(group_end_[g]);
    if (const int i = pinned_of_group_[g]; i >= 0) {  // its columns are in their own order
      const double* w = v.data() + k0;
      PinnedSquare& sq = pinned_[static_cast<size_t>(i)];
      sq.vc = w[8];
      sq.d1 = 0.5 * (w[1] - w[0]);
      sq.d2 = 0.5 * (w[2] - w[0]);
    } else {
      for (size_t i = k0; i < k1; ++i) mo_v_[i] = v[static_cast<size_t>(mass_order_[i])];
    }
    k0 = k1;
  }
}

// Uncapped: a_i = max over the cell's columns of v - lambda . y (a cell's
// columns are contiguous), the chosen column per cell (column generation
// reads it); K = max_i a_i is returned.
double KnapsackPricer::price_uncapped(const std::vector<double>& v, double lx, double ly) {
  double best_any = -kInf;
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
    group_best_.push_back(a);
    best_any = std::max(best_any, a);
  }
  return best_any;
}

// Capped, the pieces: per group the upper concave envelope of (0, 0) and the
// points (cap_k, cap_k a_k) (the best value of a group mass m: sum_k
// u_k/cap_k <= 1 mixes its sites with the origin), as pieces_ of decreasing
// slope within each group.
KnapsackPricer::SquareSlopes KnapsackPricer::square_slopes(const PinnedSquare& sq, double lx, double ly) {
  SquareSlopes s;
  s.a = sq.vc - lx * sq.cx - ly * sq.cy;
  s.p1 = sq.d1 - (lx * sq.e1x + ly * sq.e1y);
  s.p2 = sq.d2 - (lx * sq.e2x + ly * sq.e2y);
  s.t = std::abs(s.p1) + std::abs(s.p2);
  return s;
}

int KnapsackPricer::square_pieces(const PinnedSquare& sq, const SquareSlopes& s, Piece* out) {
  const double a = s.a, t = s.t;
  const int corner = sq.first + (s.p1 >= 0.0 ? 1 : 0) + (s.p2 >= 0.0 ? 2 : 0);
  const double q = sq.cap;
  if (!(t > 0.0)) {
    out[0] = {a, q, sq.group, 1, -1, sq.first + 8};
    return 1;
  }
  out[0] = {a + t, 0.25 * q, sq.group, 1, -1, corner};
  out[1] = {a, 0.5 * q, sq.group, 2, corner, corner + 4};
  out[2] = {a - t, 0.25 * q, sq.group, 3, corner + 4, sq.first + 8};
  return 3;
}

void KnapsackPricer::build_pieces(const std::vector<OuterColumn>& columns, double lx, double ly, bool pinned_too) {
  pieces_.clear();
  const double* mv = mo_v_.data();
  const double* mx = mo_x_.data();
  const double* my = mo_y_.data();
  const double* mcap = mo_cap_.data();
  size_t k0 = 0;
  for (size_t gi = 0; gi < group_end_.size(); ++gi) {
    const size_t k1 = static_cast<size_t>(group_end_[gi]);
    if (const int pi = pinned_of_group_[gi]; pi >= 0) {  // closed form (knapsack_pricer.h)
      if (pinned_too) {
        const PinnedSquare& sq = pinned_[static_cast<size_t>(pi)];
        Piece pieces[3];
        const int n = square_pieces(sq, square_slopes(sq, lx, ly), pieces);
        pieces_.insert(pieces_.end(), pieces, pieces + n);
      }
      k0 = k1;
      continue;
    }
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
      pieces_.push_back({(chain[i].value - chain[i - 1].value) / length, length, columns[k0].cell,
                         static_cast<int>(i), chain[i - 1].column, chain[i].column});
    }
    k0 = k1;
  }
}

// Capped, the fill: the knapsack takes the envelopes' pieces by decreasing
// slope until the mass is 1; their sum K is kept in fill_sum_ (the mass in
// fill_mass_, short of 1 only if the caps cannot reach it, which they always
// can: they sum to 1 / f >= 1), the solution's moments in solution_x_,
// solution_y_, solution_value_.
bool KnapsackPricer::by_slope(const Piece& p, const Piece& q) {
  if (p.slope != q.slope) return p.slope > q.slope;
  return p.group != q.group ? p.group < q.group : p.order < q.order;
}

void KnapsackPricer::reset_fill() {
  fill_mass_ = fill_sum_ = 0.0;
  solution_x_ = solution_y_ = solution_value_ = 0.0;
  if (record_) record_->clear();
}

// Takes `take` of piece p: it moves weight t cap from its `from` column to
// its `to` column (t = take / length; `from` -1: the origin).
void KnapsackPricer::take_piece(const Piece& p, double take) {
  const std::vector<OuterColumn>& columns = *fill_columns_;
  const std::vector<double>& v = *fill_values_;
  const double t = take / p.length;
  double ax = 0.0, ay = 0.0, av = 0.0;
  if (p.from >= 0) {
    const OuterColumn& c = columns[static_cast<size_t>(p.from)];
    ax = c.cap * c.x;
    ay = c.cap * c.y;
    av = c.cap * v[static_cast<size_t>(p.from)];
  }
  const OuterColumn& c = columns[static_cast<size_t>(p.to)];
  if (record_) {
    if (p.from >= 0) record_->emplace_back(p.from, -t * columns[static_cast<size_t>(p.from)].cap);
    record_->emplace_back(p.to, t * c.cap);
  }
  fill_sum_ += take * p.slope;
  fill_mass_ += take;
  solution_x_ += t * (c.cap * c.x - ax);
  solution_y_ += t * (c.cap * c.y - ay);
  solution_value_ += t * (c.cap * v[static_cast<size_t>(p.to)] - av);
  last_slope_ = p.slope;
}

// Takes a pinned square whole: its three pieces sum to the centre at its cap.
void KnapsackPricer::take_square(const PinnedSquare& sq, double a) {
  if (record_) record_->emplace_back(sq.first + 8, sq.cap);
  fill_sum_ += sq.cap * a;
  fill_mass_ += sq.cap;
  solution_x_ += sq.cap * sq.cx;
  solution_y_ += sq.cap * sq.cy;
  solution_value_ += sq.cap * sq.vc;
}

// Weighted quickselect over list[lo, hi) instead of a full sort (the sort
// was most of the time): a range is split at a pivot slope (the median of
// three of its slopes; the pieces strictly steeper first); the steeper part
// is taken whole if the mass stays below 1, else the search goes into it,
// until the piece where the mass reaches 1 is in a short range. Where the
// pivot splits nothing off (equal slopes), the range is split at its median
// by the full order instead. Within a group slopes strictly decrease, so its
// pieces are taken in order.
void KnapsackPricer::select_and_take(std::vector<Piece>& list, size_t lo, size_t hi) {
  const size_t end = hi;
  while (hi - lo > 32) {
    const double s0 = list[lo].slope, s1 = list[lo + (hi - lo) / 2].slope, s2 = list[hi - 1].slope;
    const double pivot = std::max(std::min(s0, s1), std::min(std::max(s0, s1), s2));
    auto first = list.begin() + static_cast<long>(lo), last = list.begin() + static_cast<long>(hi);
    size_t mid = static_cast<size_t>(std::partition(first, last, [pivot](const Piece& p) { return p.slope > pivot; }) -
                                     list.begin());
    if (mid == lo || mid == hi) {
      mid = lo + (hi - lo) / 2;
      std::nth_element(first, list.begin() + static_cast<long>(mid), last, by_slope);
    }
    double m_top = 0.0;
    for (size_t i = lo; i < mid; ++i) m_top += list[i].length;
    if (fill_mass_ + m_top >= 1.0) {
      hi = mid;
    } else {
      for (size_t i = lo; i < mid; ++i) take_piece(list[i], list[i].length);
      lo = mid;
    }
  }
  std::sort(list.begin() + static_cast<long>(lo), list.begin() + static_cast<long>(hi), by_slope);
  for (size_t i = lo; i < hi && fill_mass_ < 1.0; ++i) take_piece(list[i], std::min(list[i].length, 1.0 - fill_mass_));
  if (fill_mass_ < 1.0 && hi < end) {
    // Round-off at the split: continue into the rest in order.
    std::sort(list.begin() + static_cast<long>(hi), list.begin() + static_cast<long>(end), by_slope);
    for (size_t i = hi; i < end && fill_mass_ < 1.0; ++i)
      take_piece(list[i], std::min(list[i].length, 1.0 - fill_mass_));
  }
}

// Takes every piece steeper than `top` whole, in any order, and selects the
// band [bottom, top] as above. The fill is the knapsack's (up to summation
// order) when the steeper pieces' mass stays below 1 and the band's brings
// it to 1 (then the band holds the split, and every tie with it); false
// otherwise (the accumulators then hold nothing of use).
bool KnapsackPricer::fill_band(double lx, double ly, double top, double bottom, bool pinned_implicit) {
  reset_fill();
  band_.clear();
  double band_mass = 0.0;
  auto classify = [&](const Piece& p) {
    if (p.slope > top) {
      take_piece(p, p.length);
    } else if (p.slope >= bottom) {
      band_.push_back(p);
      band_mass += p.length;
    }
  };
  if (pinned_implicit) {  // the pinned squares' pieces, from their closed form (not in pieces_)
    for (const PinnedSquare& sq : pinned_) {
      const SquareSlopes sl = square_slopes(sq, lx, ly);
      if (sl.a - sl.t > top) {
        take_square(sq, sl.a);
        continue;
      }
      if (sl.a + sl.t < bottom) continue;
      Piece pieces[3];
      const int n = square_pieces(sq, sl, pieces);
      for (int i = 0; i < n; ++i) classify(pieces[i]);
    }
  }
  for (const Piece& p : pieces_) classify(p);
  if (!(fill_mass_ < 1.0 && fill_mass_ + band_mass >= 1.0)) return false;
  select_and_take(band_, 0, band_.size());
  return fill_mass_ >= 1.0;
}

// The fill from scratch: every piece in pieces_ (pinned squares included).
// Many pieces: first a band of slopes around the one where the mass reaches
// 1, estimated from every kPieceSample-th piece; where the estimate misses,
// the whole list is selected. Either way the fill is the same up to
// summation order.
void KnapsackPricer::fill_pieces() {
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
    if (fill_band(0.0, 0.0, top, bottom, false)) return;
  }
  reset_fill();
  select_and_take(pieces_, 0, pieces_.size());
}

double KnapsackPricer::price(const std::vector<OuterColumn>& columns, const std::vector<double>& v, double lx, double ly,
                             double copx, double copy) {
  ++prices_;
  chosen_.clear();
  group_best_.clear();
  double k_value;
  if (capped_) {
    fill_columns_ = &columns;
    fill_values_ = &v;
    // Near the last split of the same problem first (threshold memory):
    // the pinned squares' pieces are then never stored, and most squares
    // are taken or dropped whole. The band widens 8x where it missed, then
    // the fill starts from scratch.
    bool done = false;
    Threshold* memory = threshold_;
    if (memory && std::isfinite(memory->sigma) && memory->band > 0.0) {
      build_pieces(columns, lx, ly, false);
      for (int attempt = 0; attempt < 2 && !done; ++attempt) {
        const double band = memory->band * (attempt ? 8.0 : 1.0);
        done = fill_band(lx, ly, memory->sigma + band, memory->sigma - band, true);
      }
    }
    if (!done) {
      build_pieces(columns, lx, ly, true);
      fill_pieces();
    }
    if (!(fill_mass_ >= 1.0)) return kInf;  // caps sum to 1 / f >= 1: unreachable
    if (memory) {
      // The next band: four times the split's last move, at least
      // kBandFloor (1 + |sigma|).
      const double floor = kBandFloor * (1.0 + std::abs(last_slope_));
      memory->band = std::isfinite(memory->sigma) ? std::max(4.0 * std::abs(last_slope_ - memory->sigma), floor) : floor;
      memory->sigma = last_slope_;
    }
    k_value = fill_sum_;
  } else {
    k_value = price_uncapped(v, lx, ly);
  }
  return lx * copx + ly * copy + k_value + 4.0 * kOuterRoundoff * (1.0 + std::abs(lx) + std::abs(ly));
}

}  // namespace pullbounds::solve
