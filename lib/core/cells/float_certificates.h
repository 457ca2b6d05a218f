#pragma once
// Certificates rounded outward to single-precision values (stored as float64).
//
// A table stores each cell's certificate (k0, k1), the bound k0 + k1 sin(rho)
// on [rho_a, rho_b] (tables/SCHEMA.md). Full double precision is noise here:
// the cells' excess over the curve is ~1e-3 rad/m, a double's last bits are
// 1e-16 |omega|, and random low mantissa bits are what deflate cannot
// compress (they were ~40% of the MIT table). So every certificate is moved
// outward to values a float32 represents exactly; the datasets stay float64
// (every reader unchanged), and shuffle + deflate compress the zero low bytes
// away.
//
// Why the rounded certificate still holds (upper side; the lower is the
// mirror image). Let s = sin(rho) on the cell and k1' be k1 rounded to a
// float32 value.
//  - If s >= 0 on the whole cell (mechanics::sin_range), k1' is rounded up
//    (k1' >= k1) and k0' is k0 rounded up: k0' + k1' s >= k0 + k1 s.
//  - If s <= 0 on the whole cell, k1' is rounded down and k0' up: the same.
//  - Otherwise k1' is the nearest float32 and k0' >= k0 + |k1 - k1'| (the
//    difference is exact in double, by Sterbenz' lemma, as |k1'| and |k1| are
//    within a factor 2; the sum is rounded up by one double ulp before it is
//    rounded up to float32): k0' + k1' s >= k0 + k1 s - |k1 - k1'| |s| +
//    |k1 - k1'| >= k0 + k1 s as |s| <= 1.
// Zeros stay zeros (0 is a float32), so a sine cell keeps k0 = 0 and a
// constant cell k1 = 0: the kinds' meanings survive. The loosening is at
// most two float32 ulps, 2.4e-7 |k|: 1e-5 rad/m at 45 rad/m, invisible
// against the cells' excess. A coefficient beyond float32's range, or not
// finite, is left as it is (still valid, only not compressible).

#include "pullbounds/cell_set.h"

namespace pullbounds::cells {

// Rounds every certified cell of `cells` outward as above, in place. Cells
// whose status is not Ok carry no claim and are left as they are.
void round_certificates_to_float(CellSet& cells);

}  // namespace pullbounds::cells
