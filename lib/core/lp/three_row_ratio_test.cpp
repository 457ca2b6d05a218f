// ThreeRowSimplex's dual ratio test with bound flipping: the sampled turn
// threshold, the gathering of candidates below it and the passing of
// breakpoints (lp/three_row_simplex.h has the method).
#include "lp/three_row_detail.h"
#include "lp/three_row_kernels.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pullbounds::solve {
using namespace simplex_kernels;
using namespace simplex_detail;

// Selection instead of sorting: the breakpoints are partitioned around a
// pivot ratio (expected O(k) in all, like quickselect); a block of smaller
// ratios whose weights the slope covers is passed whole, otherwise the search
// continues inside it. On success candidates_[0, turn) are the passed columns
// and candidates_[chosen] enters; `residual` is the slope left after passing
// candidates_[0, turn] (> 0 only when a complete set was passed whole: the
// row is infeasible). Among the breakpoints tied with the turning one (within
// kDegenerateStep), the largest pivot is chosen. A partial set (the
// candidates with ratio <= threshold + kDegenerateStep) fails when the slope
// outlasts it or the turn's ratio exceeds `threshold` (its tie window could
// then reach a ratio left out).
bool ThreeRowSimplex::pass_breakpoints(double slope, size_t count, bool complete, double threshold, size_t& turn,
                                       size_t& chosen, double& residual) {
  auto& c = candidates_;
  auto at = [&c](size_t i) { return c.begin() + static_cast<long>(i); };
  size_t lo = 0, hi = count;
  while (hi - lo > 16) {
    const double a = c[lo].ratio, m = c[lo + (hi - lo) / 2].ratio, z = c[hi - 1].ratio;
    const double pivot = std::max(std::min(a, m), std::min(std::max(a, m), z));  // median of three
    size_t split = static_cast<size_t>(
        std::partition(at(lo), at(hi), [pivot](const Candidate& v) { return v.ratio < pivot; }) - c.begin());
    if (split == lo) {
      // The pivot is the smallest ratio: split off the block equal to it instead.
      split = static_cast<size_t>(
          std::partition(at(lo), at(hi), [pivot](const Candidate& v) { return v.ratio <= pivot; }) - c.begin());
      if (split == hi) break;  // all equal: scan them below
    }
    double w = 0.0;
    for (size_t i = lo; i < split; ++i) w += c[i].weight;
    if (slope - w > 0.0) {
      slope -= w;  // the whole block is passed
      lo = split;
    } else {
      hi = split;  // the turn is inside the block
    }
  }
  std::sort(at(lo), at(hi), [](const Candidate& v, const Candidate& u) { return v.ratio < u.ratio; });
  for (size_t i = lo; i < hi; ++i) {
    if (slope - c[i].weight > 0.0 && (i + 1 < count || !complete)) {
      slope -= c[i].weight;
      continue;
    }
    if (!complete && !(c[i].ratio <= threshold)) return false;
    turn = i;
    chosen = i;
    for (size_t k = i + 1; k < hi && c[k].ratio <= c[i].ratio + kDegenerateStep; ++k)
      if (c[k].pivot > c[chosen].pivot) chosen = k;
    residual = slope - c[i].weight;
    return true;
  }
  return false;  // a partial set passed whole (a complete one always turns)
}

double ThreeRowSimplex::gather_limit(double threshold) {
  // Above the threshold by two tie windows and a relative margin far above
  // the rounding of the comparison, so every ratio a turn at or below the
  // threshold can see in its tie window is gathered.
  return threshold * (1.0 + kLimitMargin) + 2.0 * kDegenerateStep;
}

size_t ThreeRowSimplex::gather_candidates(double limit, bool all, const Candidate* extra, size_t extras) {
  // The indices first, then the few candidates themselves, their ratio
  // divided out. `all`: every candidate (numerator < +inf), branch-free
  // (every column writes its slot, the count advances only for candidates);
  // otherwise those flag_candidates flagged in keep_, eight flags to a word
  // (most words hold none).
  const double* num = numerator_.data();
  const double* piv = pivot_.data();
  int* index = index_.data();
  size_t picked = 0;
  if (all) {
    for (int j = 0; j < n_; ++j) {
      index[picked] = j;
      picked += num[j] < kInf ? 1 : 0;
    }
  } else {
    const uint8_t* keep = keep_.data();
    for (int base = 0; base < n_; base += 8) {
      uint64_t word;
      std::memcpy(&word, keep + base, sizeof word);  // keep_ is padded to a multiple of 8 with zeros
      while (word != 0) {
        index[picked++] = base + __builtin_ctzll(word) / 8;
        word &= word - 1;  // each flag is the low bit of its byte
      }
    }
  }
  const double* up = cols_.upper;
  Candidate* slot = candidates_.data();
  for (size_t k = 0; k < picked; ++k) {
    const int j = index[k];
    slot[k] = {num[j] / piv[j], piv[j] * up[j], piv[j], j};
  }
  size_t count = picked;
  for (size_t k = 0; k < extras; ++k)
    if (all || extra[k].ratio <= limit) slot[count++] = extra[k];
  return count;
}

double ThreeRowSimplex::turn_threshold(double slope, const simplex_detail::PivotRow& row, const double* cost, const Candidate* extra,
                                       size_t extras) const {
  // A histogram of every kSampleStride-th column's weight (times the stride),
  // plus the extras: an estimate of where the turn is, and only that. The
  // ratio test checks that the slope does not outlast the candidates at or
  // below the threshold, and widens the set when it does.
  // Every ratio counted at or below a bucket is below that bucket's top
  // (ratio_bucket(num, piv)), so the threshold is never below the sampled
  // turn (the ratios' log2 are read to within 0.09 of an octave, the
  // buckets are a quarter octave apart). The buckets are first
  // listed with their weights, so that only the range they span is cleared
  // and scanned (a sample's ratios rarely spread over more than a few).
  const double* up = cols_.upper;
  const int8_t* st = status_.data();
  int* bucket_of = sample_bucket_.data();
  double* weight_of = sample_weight_.data();
  // The top bucket (non-candidates, +inf; ratios from about 2^13.75 up) is never
  // scanned: it is left out (branch-free: the slot is written, the count
  // does not advance).
  constexpr int top = kRatioBuckets - 1;
  int samples = 0, lo = top, hi = 0;
  for (int j = 0; j < n_; j += kSampleStride) {
    double num, piv;
    ratio_parts(row, cost[j], cols_.x[j], cols_.y[j], up[j], st[j], num, piv);
    const int b = ratio_bucket(num, piv);
    bucket_of[samples] = b;
    weight_of[samples] = kSampleStride * piv * up[j];
    const bool scanned = b < top;
    samples += scanned ? 1 : 0;
    lo = scanned ? std::min(lo, b) : lo;
    hi = scanned ? std::max(hi, b) : hi;
  }
  for (size_t k = 0; k < extras; ++k) {
    const int b = ratio_bucket(extra[k].ratio);
    if (b == top) continue;
    bucket_of[samples] = b;
    weight_of[samples++] = extra[k].weight;
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  if (samples == 0) return kInf;
  double h[kRatioBuckets];
  std::fill(h + lo, h + hi + 1, 0.0);
  for (int k = 0; k < samples; ++k) h[bucket_of[k]] += weight_of[k];
  const double need = slope * kSampleSafety;
  double sum = 0.0;
  for (int bucket = lo; bucket <= hi; ++bucket) {
    sum += h[bucket];
    if (sum > need) return bucket_top(bucket);
  }
  return kInf;  // the turn is in the open top bucket (or the slope outlasts every candidate)
}

}  // namespace pullbounds::solve
