#pragma once
/// \file
/// What the cell envelope and the linear bound (pullbounds/cell_envelope.h,
/// linear_bound.h) share about their node grids over [-pi, pi]: an O(1)
/// bucket index from rho to the interval holding it, and the continuous join
/// of per-interval end values at the nodes. Header-only; namespace detail: not
/// part of the API.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pullbounds::detail {

/// Uniform buckets over [x.front(), x.back()], each holding the interval that
/// contains the bucket's start; a lookup then scans a step or two from there.
class NodeBuckets {
 public:
  NodeBuckets() = default;
  NodeBuckets(const std::vector<double>& x, size_t max_buckets) {
    const size_t n = x.size() - 1;
    const size_t nb = std::min(4 * n, max_buckets);
    bucket_.resize(nb);
    x0_ = x.front();
    scale_ = static_cast<double>(nb) / (x.back() - x.front());
    size_t c = 0;
    for (size_t k = 0; k < nb; ++k) {
      const double start = x0_ + static_cast<double>(k) / scale_;
      while (c + 1 < n && x[c + 1] <= start) ++c;
      bucket_[k] = static_cast<uint32_t>(c);
    }
  }
  /// The interval of the bucket holding r (r clamped into the grid's buckets):
  /// the callers' scans start here.
  size_t start(double r) const {
    const double y = (r - x0_) * scale_;
    size_t k = y <= 0.0 ? 0 : static_cast<size_t>(y);
    if (k >= bucket_.size()) k = bucket_.size() - 1;
    return bucket_[k];
  }

 private:
  std::vector<uint32_t> bucket_;
  double x0_ = 0, scale_ = 0;
};

/// Node values of a continuous join: V_j = the sigma-larger of interval j-1's
/// value at its right end and interval j's at its left end (sigma = +1 for an
/// upper bound, -1 for a lower one); the end nodes are one node of the circle
/// (V_0 = V_n = the sigma-larger of interval 0's left and interval n-1's right
/// end value). left_end[c] / right_end[c]: interval c's values at its ends.
inline std::vector<double> join_at_nodes(const std::vector<double>& left_end, const std::vector<double>& right_end,
                                         double sigma) {
  const size_t n = left_end.size();
  std::vector<double> v(n + 1);
  for (size_t j = 1; j < n; ++j) v[j] = sigma * std::max(sigma * right_end[j - 1], sigma * left_end[j]);
  v[0] = v[n] = sigma * std::max(sigma * left_end[0], sigma * right_end[n - 1]);
  return v;
}

}  // namespace pullbounds::detail
