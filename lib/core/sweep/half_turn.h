#pragma once
// The half-turn symmetry of a pulled slider (docs/theory.md §4.5), and how a
// sweep uses it to solve and certify only rho in [-pi, 0].
//
// Claim. For every class K (exact, fraction, Peshkin, and the continuous
// object's outer sets) and every rho, the feasible set satisfies
//
//   Omega_K(rho + pi) = -Omega_K(rho),  so
//   omega_hi(rho + pi) = -omega_lo(rho),  omega_lo(rho + pi) = -omega_hi(rho).
//
// Proof. The contact frame at rho + pi is the frame at rho turned by pi about
// the contact (the CoP c = d (sin rho, -cos rho) becomes -c): every support
// point x becomes -x. Under the twist (0, 1, -omega) the point -x moves with
//   v(-x; -omega) = (-omega x2, 1 + omega x1) = v(x; omega),
// the same velocity, and its moment about the contact is
//   g(-x; -omega) = -(-x1 - omega |x|^2) / |v| = -g(x; omega).
// The COR of -omega is (1/omega, 0) = -(x_r, 0): the COR columns of one frame
// are those of the other (moments -|x_r| and +|x_r|, a symmetric pair; the
// COR is inside the turned outline exactly when it is inside the outline).
// A distribution p of K at rho (p >= 0, sum p = 1, sum p_i x_i = c, p_i <= U)
// is one of K at rho + pi with the points negated (sum p_i (-x_i) = -c; the
// class rules do not depend on rho), and sum_i p_i g_i is negated with omega.
// So omega is feasible at rho exactly when -omega is feasible at rho + pi. The
// outer sets (docs/theory.md §10) are regions and points of the body turned
// with the frame, with the same moment function, so the argument holds for
// their integrals term by term.
//
// Cells. A certified cell on [a, b], omega_hi <= k0 + k1 sin(rho) and
// omega_lo >= l0 + l1 sin(rho), gives on [a + pi, b + pi], as
// sin(rho' - pi) = -sin(rho'):
//   omega_hi(rho') = -omega_lo(rho' - pi) <= -l0 + l1 sin(rho'),
//   omega_lo(rho') = -omega_hi(rho' - pi) >= -k0 + k1 sin(rho'),
// i.e. upper (-l0, l1), lower (-k0, k1), the same kind and status. Negation is
// exact in floating point, and the outward float32 rounding of
// float_certificates.h is preserved (its direction rule turns with the sign
// of sin, and so does the side).
//
// Floating point. The mirrored ends are the grid's own nodes where the first
// half's ends are nodes, and fl(e + pi) elsewhere; each is checked to lie
// within kHalfTurnSlack of e + pi. The proven intervals [e + pi, e' + pi]
// tile the second half exactly; the stored ends sit at most that far from
// them. That is the size of the rounding of the frame's rotation at every
// node (cos and sin of a double rho), which every cell already lives with.
//
// Point solves differ from a direct solve at rho + pi by at most the solver's
// tolerance (each end is returned on its outer side within it, on both grids).

#include "pullbounds/cell_set.h"

#include <cstddef>
#include <vector>

namespace pullbounds::sweep {

// How far (rad) a mirrored grid node or cell end may lie from e + pi: four
// ulps of pi (rho_count's formula rounds twice; fl(e + pi) once, plus the
// rounding of pi itself).
inline constexpr double kHalfTurnSlack = 4 * 4.440892098500626e-16;

// m when `rho` (increasing) is symmetric under the half turn: 2m + 1 nodes,
// rho[m] == 0, and |rho[j + m] - (rho[j] + pi)| <= kHalfTurnSlack for
// j = 0..m (so rho[0] = -pi and rho[2m] = pi up to that). 0 otherwise (an
// even count, another range, uneven spacing): the caller then solves every
// rho itself.
size_t half_turn_split(const std::vector<double>& rho);

// Fills the point values at j = m + 1 .. 2m from those at j - m:
// omega_lo[j] = -omega_hi[j - m], omega_hi[j] = -omega_lo[j - m], the same
// status. The three arrays hold 2m + 1 values each (checked; throws
// std::invalid_argument otherwise).
void mirror_point_values(size_t m, std::vector<double>& omega_lo, std::vector<double>& omega_hi,
                         std::vector<BoundStatus>& status);

// The cells on [grid[0], grid[2m]] from `first_half`, cells on
// [grid[0], grid[m]] = [-pi, 0]: first_half's cells, then each mirrored as
// above, in order. A first-half end equal to grid[j] becomes grid[j + m];
// any other end e becomes fl(e + pi). `grid` must satisfy half_turn_split(grid)
// == m; throws std::invalid_argument if first_half does not span [grid[0],
// grid[m]] or a mirrored end is out of order or further than kHalfTurnSlack
// from e + pi.
CellSet mirror_cells(const CellSet& first_half, const std::vector<double>& grid, size_t m);

}  // namespace pullbounds::sweep
