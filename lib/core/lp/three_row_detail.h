#pragma once
// The three-row simplex's constants and the ratio test's bucket arithmetic,
// shared by its files (three_row_simplex.cpp, three_row_ratio_test.cpp);
// internal to lib/core/lp.

#include "lp/three_row_simplex.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace pullbounds::solve::simplex_detail {
// Iteration cap: generous multiple of the column count (simplex rarely needs more than ~3 per row).
inline constexpr int kIterationsPerColumn = 20;
inline constexpr int kMinIterationCap = 1000;
// Singular pivots undone for one basis before the solve gives up (iterate()).
inline constexpr int kMaxExcludedPivots = 64;
inline constexpr double kDegenerateStep = 1e-14;
// Dual path: pivots before falling back to the primal simplex. Warm-started
// solves need a handful; a cold start one per basic column plus the rows.
inline constexpr int kDualIterationCap = 200;
// The dual ratio test's histogram, in quarter octaves: bucket b holds the
// ratios r with floor(4 L(r)) = b - kBucketOffset, L the bit-pattern log2
// below (bucket 0: every ratio below about 2^-50, zeros too; the top bucket:
// from about 2^13.75 up, +inf too, where the selection takes every
// candidate).
inline constexpr int kRatioBuckets = 256;
inline constexpr int kBucketOffset = 200;  // the bucket of ratio 1
// The histogram samples every kSampleStride-th column and asks for
// kSampleSafety times the slope; a threshold too low costs a second gather
// 16 times further out, then one of every candidate. On make bench's
// ~600-point fraction solves these constants gather ~38 candidates per ratio
// test for a turn at the ~10th; a denser sample or a larger safety gathers
// more than it saves.
inline constexpr int kSampleStride = 16;
inline constexpr double kSampleSafety = 1.5;
// Relative margin of the gathering limit over the threshold (see gather_candidates).
inline constexpr double kLimitMargin = 1e-12;

// The bucket of num / piv without the division. For a positive normal
// double v = 2^e (1 + f), L(v) = bits(v) / 2^52 - 1023 = e + f lies in
// [log2 v - 0.0861, log2 v] (f <= log2(1 + f) <= f + 0.0861 on [0, 1]), so
// q = floor(4 (L(num) - L(piv))), the bit-pattern difference shifted by 50,
// has log2(num / piv) < (q + 1.35) / 4: every ratio in bucket b is below
// bucket_top(b) = 2^((b - kBucketOffset + 2) / 4). (+inf numerators land in
// the top bucket, zero numerators in bucket 0; pivots are normal, above the
// pivot floor.)
inline int64_t bits_of(double v) {
  int64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}
inline int ratio_bucket(double num, double piv) {
  // Unsigned: a numerator of -0.0 has the pattern of INT64_MIN, and the signed
  // difference would overflow (undefined); the wrapped difference, read back
  // as signed, is the value this has always used (it lands in a clamped bucket).
  const int64_t q = static_cast<int64_t>(static_cast<uint64_t>(bits_of(num)) - static_cast<uint64_t>(bits_of(piv))) >> 50;
  return static_cast<int>(std::clamp<int64_t>(q + kBucketOffset, 0, kRatioBuckets - 1));
}
inline int ratio_bucket(double ratio) { return ratio_bucket(ratio, 1.0); }
inline double bucket_top(int b) {
  static const double kQuarterPowers[4] = {1.0, 1.189207115002721, 1.4142135623730951, 1.681792830507429};  // 2^(k/4)
  const int k = b - kBucketOffset + 2;
  return std::ldexp(kQuarterPowers[k & 3], k >> 2);  // floor division by 4 for negative k too
}

}  // namespace pullbounds::solve::simplex_detail
