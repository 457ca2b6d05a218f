#pragma once
// The O(n) passes of the three-row simplex (lp/three_row_simplex.h), apart
// from the algorithm: pricing, the dual ratio test's arithmetic and candidate
// flags, the dual start's bound assignment, the capped mass and the solution
// dots. Each is a plain loop with one clone per vector width (AVX-512, AVX2,
// baseline; GCC target_clones, picked at load time), built without FMA
// contraction (-ffp-contract=off, lib/core/CMakeLists.txt), so every clone
// returns the same bits as the scalar loop: which clone runs decides the
// speed, never a result. Sums over all columns keep four partial sums (lane
// j mod 4, the tail in lane 0) combined in a fixed order.

#include "lp/three_row_simplex.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace pullbounds::solve::simplex_kernels {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The dual ratio test's per-column arithmetic for row r of B^-1 (r0, r1, r2)
// and duals (p0, p1, p2): column j's pivot |alpha_j| and, if its move off its
// bound helps (the column is a candidate), the numerator of its ratio
// max(d_j, 0); +inf for the others. No division: the ratio test compares
// d_j <= t |alpha_j| and divides only for the few candidates it keeps.
// `lower`: the column is at 0 (else at its cap); `nonbasic`: it may move.
using simplex_detail::PivotRow;
inline void ratio_core(const PivotRow& row, double cost, double x, double y, double u, bool lower, bool nonbasic,
                       double& numerator, double& pivot) {
  const double alpha = row.r0 + row.r1 * x + row.r2 * y;
  const double red = cost - (row.p0 + row.p1 * x + row.p2 * y);
  const double side = lower ? row.toward : -row.toward;  // alpha * side > 0: the column helps
  const double a = std::abs(alpha);
  const double d = std::max(lower ? red : -red, 0.0);
  const bool ok = nonbasic & (u > 0.0) & (alpha * side > 0.0) & (a > row.pivot_floor);
  numerator = ok ? d : kInf;
  pivot = a;
}
// The same from a status code (0 lower, 1 upper, 2 basic).
inline void ratio_parts(const PivotRow& row, double cost, double x, double y, double u, int8_t status,
                        double& numerator, double& pivot) {
  ratio_core(row, cost, x, y, u, status == 0, status != 2, numerator, pivot);
}

// Dantzig pricing over the n real columns, vectorised: gain[j] = the
// improvement rate of moving column j off its bound (d_j = c_j - pi . a_j,
// gain -d_j at the lower bound, d_j at the upper), 0 for basic and fixed
// columns; returns max(0, max_j gain[j]). The same arithmetic per column as a
// scalar loop (no FMA: -ffp-contract=off), so the entering column, the first
// index attaining the maximum, is the one the scalar rule picks. One clone
// per vector width (ifunc).
//
// Why the statuses are first widened into `gain` by a loop of their own: a
// loop that mixes the one-byte statuses with doubles is vectorised 32 columns
// at a time (the byte type sets the width), which spills the doubles' many
// registers to the stack; measured on make bench's ~600-point exact solves,
// the split makes a cold pair 16% faster. The same holds for every pass
// below: each loop reads and writes one width.
double price_columns(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                     const double* __restrict up, const int8_t* __restrict st, int n, double p0, double p1, double p2,
                     bool phase_one, double* __restrict gain);

// ratio_core for every real column, vectorised (clones as above; the same
// operations per column at every width). The bound comes from at_cap (p_j of
// a nonbasic column: > 0 at its cap, 0 at 0; the dual path keeps it), not
// from the status bytes (see price_columns: doubles only in this loop); the
// basic columns, at_cap 0 like a column at 0, are the caller's to exclude.
void dual_ratios(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                 const double* __restrict up, const double* __restrict at_cap, int n, PivotRow row,
                 double* __restrict numerator, double* __restrict pivot);

// keep[j] = 1 for the candidates with numerator <= limit pivot, 0 for the
// others (+inf: not a candidate, whatever the limit); vectorised as above (a
// loop of its own: the byte flags would set the width of dual_ratios' loop).
void flag_candidates(const double* __restrict numerator, const double* __restrict pivot, int n, double limit,
                     uint8_t* __restrict keep);

// The dual start's pass (vectorised, clones as above): every column with
// u_j > 0 to the bound its reduced cost d_j = c_j - pi . a_j asks for
// (d_j < -tol: the cap; d_j > tol: 0; in between the bound it had), fixed
// columns to 0, as p_j in at_cap (in: the bound it had, > 0 at the cap;
// out: u_j at the cap, else 0); returns sum_j p_j (1, x_j, y_j), equal bit
// for bit to moved_mass of the new at_cap. Doubles only (see price_columns);
// the basic columns are the caller's to handle (a basic column's old p_j is
// 0 and its d_j about 0, so it normally stays at 0).
Eigen::Vector3d assign_bounds(const double* __restrict cost, const double* __restrict x, const double* __restrict y,
                              const double* __restrict up, int n, double p0, double p1, double p2, double tol,
                              double* __restrict at_cap);

// The status bytes of the real columns from p_j (basic ones kept), after
// assign_bounds; a loop of bytes and one double per column.
void statuses_from_bounds(const double* __restrict at_cap, int n, int8_t* __restrict st);

// sum_j m_j (1, x_j, y_j) in the lanes above (clones as above).
Eigen::Vector3d moved_mass(const double* __restrict m, const double* __restrict x, const double* __restrict y, int n);

// sum_j v_j m_j and sum_j w_j m_j in the lanes above, in one pass (clones
// as above); w may be null (then 0).
void lane_dots(const double* __restrict v, const double* __restrict w, const double* __restrict m, int n,
               double& sv, double& sw);

}  // namespace pullbounds::solve::simplex_kernels
