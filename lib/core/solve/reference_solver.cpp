// One of the CGAL translation units: convex hull in 3-D and the exact LP solver.
#include "solve/reference_solver.h"

#include "solve/omega_cover.h"

#include "lp/exact_lp.h"

#include "mechanics/moment.h"
#include "solve/cor_breakpoints.h"
#include "solve/frame_problem.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <cmath>
#include <optional>
#include <vector>

namespace pullbounds::solve {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Program = CGAL::Quadratic_program<double>;
using Solution = CGAL::Quadratic_program_solution<CGAL::Gmpzf>;

// Bisection of the monotone M_p0 stops below this bracket width (scaled omega).
constexpr double kRotationCentreTolerance = 1e-14;
constexpr int kMaxRootIterations = 400;
// CGAL's default (partial filtered) pricing stalls for minutes on some degenerate
// K_f feasibility LPs (CoP on the COR line); full filtered Dantzig pricing does not
// (measured: 0.09 s against > 300 s for rect1, contact 4, rho = -pi/2, 8 mm grid).
constexpr CGAL::Quadratic_program_pricing_strategy kPricing = CGAL::QP_FILTERED_DANTZIG;

// Support points with their moments at omega (from the scaled contact frame),
// plus the two COR points when the COR is inside the region. Positions are
// kept in the body frame, exactly as configured: the CoP rows of the LP and
// the hull are affine-invariant in position, and rotating would round a CoP
// that lies exactly on an edge off it, which an exact test then rejects.
struct MomentCloud {
  std::vector<double> x1, x2, g;
};

// The exact LP's cost grows with the bit length of its data: doubles with full
// 53-bit mantissas of mixed exponents make its GMP numbers explode (minutes
// per solve). Every LP datum (positions and CoP in metres, moments in scaled
// units) is rounded to a multiple of kLpQuantum = 2^-40 (~1e-12) first: a
// perturbation far below the 1e-7 bisection tolerance, applied to points and
// CoP alike, so a CoP exactly on an axis-aligned edge stays on it.
constexpr double kLpQuantum = 0x1.0p-40;
double snap(double v) { return std::nearbyint(v / kLpQuantum) * kLpQuantum; }

MomentCloud moment_cloud(const FrameProblem& fp, double omega) {
  MomentCloud c;
  const double w = omega * fp.scale;  // scaled omega
  const int n = fp.size();
  c.x1.resize(static_cast<size_t>(n));
  c.x2.resize(static_cast<size_t>(n));
  c.g.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    c.x1[i] = fp.set->points[i].x();
    c.x2[i] = fp.set->points[i].y();
    c.g[i] = mechanics::moment(fp.x1[i], fp.x2[i], w).g;
  }
  if (fp.cor_inside(omega)) {
    const double xr = mechanics::rotation_centre(w);
    const geometry::Vec2 body = fp.frame.to_body(geometry::Vec2(xr * fp.scale, 0.0));
    for (double sign : {-1.0, 1.0}) {
      c.x1.push_back(body.x());
      c.x2.push_back(body.y());
      c.g.push_back(sign * std::abs(xr));
    }
  }
  return c;
}

// LP: sum p = 1, sum p x = c, [sum p g (relation) 0], 0 <= p <= U. Returns p when feasible.
std::optional<std::vector<double>> lp_feasible(const FrameProblem& fp, const MomentCloud* cloud,
                                               CGAL::Comparison_result relation = CGAL::EQUAL) {
  std::vector<double> bx, by;
  if (!cloud)
    for (const auto& p : fp.set->points) {
      bx.push_back(p.x());
      by.push_back(p.y());
    }
  const std::vector<double>& x1 = cloud ? cloud->x1 : bx;
  const std::vector<double>& x2 = cloud ? cloud->x2 : by;
  const size_t n = x1.size();
  Program lp(CGAL::EQUAL, true, 0.0, std::isfinite(fp.mass_cap), fp.mass_cap);
  for (size_t j = 0; j < n; ++j) {
    lp.set_a(static_cast<int>(j), 0, 1.0);
    lp.set_a(static_cast<int>(j), 1, snap(x1[j]));
    lp.set_a(static_cast<int>(j), 2, snap(x2[j]));
    if (cloud) lp.set_a(static_cast<int>(j), 3, snap(cloud->g[j]));
  }
  lp.set_b(0, 1.0);
  lp.set_b(1, snap(fp.set->cop.x()));
  lp.set_b(2, snap(fp.set->cop.y()));
  if (cloud) {
    lp.set_b(3, 0.0);
    lp.set_r(3, relation);
  }
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(kPricing);
  const Solution s = CGAL::solve_linear_program(lp, CGAL::Gmpzf(), options);
  if (s.is_infeasible()) return std::nullopt;
  std::vector<double> p;
  p.reserve(n);
  for (auto it = s.variable_values_begin(); it != s.variable_values_end(); ++it)
    p.push_back(CGAL::to_double(*it));
  return p;
}

// (c, 0) in the convex hull of the cloud lifted to 3-D; flat hulls go to the LP.
// With `extra_z` the point (c, extra_z) joins the cloud: for extra_z < 0 the
// test becomes "m_max >= 0", for extra_z > 0 "m_min <= 0" (the segment from
// (c, extra_z) to a hull point passes over c only vertically).
bool hull_contains(const FrameProblem& fp, MomentCloud cloud, double extra_z = 0.0) {
  CGAL::Comparison_result relation = CGAL::EQUAL;
  if (extra_z != 0.0) {
    relation = extra_z < 0 ? CGAL::LARGER : CGAL::SMALLER;
    cloud.x1.push_back(fp.set->cop.x());
    cloud.x2.push_back(fp.set->cop.y());
    cloud.g.push_back(extra_z);
  }
  std::vector<Point3> pts;
  pts.reserve(cloud.x1.size());
  for (size_t i = 0; i < cloud.x1.size(); ++i) pts.emplace_back(cloud.x1[i], cloud.x2[i], cloud.g[i]);
  // Full-dimensional? Find three non-collinear points, then a fourth off their plane.
  size_t i1 = 1, i2 = 0;
  while (i1 < pts.size() && pts[i1] == pts[0]) ++i1;
  for (size_t k = i1 + 1; k < pts.size() && i2 == 0; ++k)
    if (!CGAL::collinear(pts[0], pts[i1], pts[k])) i2 = k;
  bool full = false;
  if (i2 != 0)
    for (size_t k = 1; k < pts.size() && !full; ++k)
      full = !CGAL::coplanar(pts[0], pts[i1], pts[i2], pts[k]);
  if (!full) {
    if (extra_z != 0.0) {  // the LP form of the one-sided test, without the extra point
      cloud.x1.pop_back();
      cloud.x2.pop_back();
      cloud.g.pop_back();
    }
    return lp_feasible(fp, &cloud, relation).has_value();
  }

  CGAL::Surface_mesh<Point3> hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  const Point3 q(fp.set->cop.x(), fp.set->cop.y(), 0.0);
  bool positive = false, negative = false;
  for (auto f : hull.faces()) {
    auto h = hull.halfedge(f);
    const Point3& a = hull.point(hull.source(h));
    const Point3& b = hull.point(hull.target(h));
    const Point3& c = hull.point(hull.target(hull.next(h)));
    const auto o = CGAL::orientation(a, b, c, q);
    positive |= (o == CGAL::POSITIVE);
    negative |= (o == CGAL::NEGATIVE);
  }
  // A closed convex polyhedron with consistently oriented faces: q is outside
  // exactly when it sees faces from both sides.
  return !(positive && negative);
}

// side 0: exists p with M_p = 0; side +1: m_max >= 0; side -1: m_min <= 0.
bool feasible(const FrameProblem& fp, double omega, int side = 0) {
  const MomentCloud cloud = moment_cloud(fp, omega);
  const CGAL::Comparison_result rel = side == 0 ? CGAL::EQUAL : side > 0 ? CGAL::LARGER : CGAL::SMALLER;
  if (fp.set->bound_class.kind == mechanics::ClassKind::Fraction) return lp_feasible(fp, &cloud, rel).has_value();
  return hull_contains(fp, cloud, side == 0 ? 0.0 : side > 0 ? -1.0 : 1.0);
}

// Root of the non-increasing M_p(omega) = sum p_i g_i(omega) inside [lo, hi] (unscaled).
double rotation_centre_of(const FrameProblem& fp, const std::vector<double>& p, double lo, double hi) {
  auto M = [&](double omega) {
    const double w = omega * fp.scale;
    double m = 0.0;
    for (int i = 0; i < fp.size(); ++i) m += p[i] * mechanics::moment(fp.x1[i], fp.x2[i], w).g;
    return m;
  };
  for (int it = 0; it < kMaxRootIterations && (hi - lo) * fp.scale > kRotationCentreTolerance; ++it) {
    const double mid = 0.5 * (lo + hi);
    (M(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

BoundResult solve_reference(const mechanics::SupportSet& set, double rho,
                            const ReferenceOptions& options) {
  BoundResult result;
  const FrameProblem fp = make_frame_problem(set, rho);
  const auto p0 = lp_feasible(fp, nullptr);
  result.evaluations = 1;
  if (!p0) {
    result.status = BoundStatus::InfeasibleClass;
    result.message = "no distribution of class " + set.bound_class.to_string() + " has this CoP";
    return result;
  }
  if (fp.cop_x1 == 0.0) return result;  // CoP on the pull line: Omega = {0}

  const double w = fp.bracket_end();  // sign(w) = sign(omega0)
  const double omega0 = rotation_centre_of(fp, *p0, std::min(0.0, w), std::max(0.0, w));

  // End on zero's side: omega0 feasible, 0 infeasible (M(0) = -c_x != 0).
  double feas = omega0, infeas = 0.0;
  auto bisect = [&](double f, double inf) {
    while (std::abs(inf - f) > options.tolerance) {
      const double mid = 0.5 * (f + inf);
      ++result.evaluations;
      (feasible(fp, mid) ? f : inf) = mid;
    }
    return inf;  // the infeasible side: the returned interval contains Omega
  };
  const double near_end = bisect(feas, infeas);

  // Far end: double until infeasible.
  feas = omega0;
  infeas = 2.0 * omega0;
  int doublings = 0;
  while ((++result.evaluations, feasible(fp, infeas))) {
    if (++doublings > options.max_doublings) {
      result.status = BoundStatus::Failed;
      result.message = "doubling did not leave the feasible set";
      return result;
    }
    feas = infeas;
    infeas *= 2.0;
  }
  const double far_end = bisect(feas, infeas);
  double lo = std::min(near_end, far_end), hi = std::max(near_end, far_end);

  // COR pieces (cor_breakpoints.h): Algorithm 1 finds the feasible interval
  // around omega0; where the COR-inside rule splits the feasible set, extend
  // each end to the outermost piece, with the one-sided monotone tests.
  const double A = std::min(0.0, w), B = std::max(0.0, w);
  const std::vector<double> bps = cor_breakpoints(fp, A, B);
  const double delta = 0.25 * options.tolerance;
  auto bisect_side = [&](double yes, double no, int side) {
    while (std::abs(no - yes) > options.tolerance) {
      const double mid = 0.5 * (yes + no);
      ++result.evaluations;
      (feasible(fp, mid, side) ? yes : no) = mid;
    }
    return no;
  };
  for (size_t i = bps.size(); i-- > 0;) {
    if (bps[i] <= hi) break;
    ++result.evaluations;
    if (!feasible(fp, bps[i] + delta, +1)) continue;
    const bool last = i + 1 == bps.size();
    const double right = last ? B : bps[i + 1] - delta;
    if (!last && (++result.evaluations, feasible(fp, right, +1))) {
      hi = bps[i + 1] + delta;
    } else {
      hi = bisect_side(bps[i] + delta, right, +1);
    }
    break;
  }
  for (size_t i = 0; i < bps.size(); ++i) {
    if (bps[i] >= lo) break;
    ++result.evaluations;
    if (!feasible(fp, bps[i] - delta, -1)) continue;
    const bool first = i == 0;
    const double left = first ? A : bps[i - 1] + delta;
    if (!first && (++result.evaluations, feasible(fp, left, -1))) {
      lo = bps[i - 1] - delta;
    } else {
      lo = bisect_side(bps[i] - delta, left, -1);
    }
    break;
  }
  if (options.cover) {
    CoverOptions co;
    co.tolerance = options.tolerance;
    co.max_lps = options.cover_max_lps;
    OmegaCover cover(co);
    for (const RootEnd which : {RootEnd::Lower, RootEnd::Upper}) {
      double& end = which == RootEnd::Lower ? lo : hi;
      const CoverResult c = cover.cover(fp, which, end);
      result.cover_lps += c.lps;
      result.cover_certified += c.certified;
      result.cover_moves += c.moves;
      if (!c.ok) {
        result.status = BoundStatus::Failed;
        result.message = c.message;
        return result;
      }
      result.proven = result.proven && c.proven;
      end = c.end;
    }
  }
  result.omega_lo = lo;
  result.omega_hi = hi;
  return result;
}

std::optional<double> solve_exact_lp(const ExactLp& in) {
  Program lp(CGAL::EQUAL, true, 0.0, false, 0.0);
  for (size_t i = 0; i < in.rows.size(); ++i) {
    const int row = static_cast<int>(i);
    for (const auto& e : in.rows[i].entries) lp.set_a(e.column, row, e.value);
    lp.set_b(row, in.rows[i].rhs);
    lp.set_r(row, in.rows[i].relation == ExactLp::Relation::Equal
                      ? CGAL::EQUAL
                      : (in.rows[i].relation == ExactLp::Relation::LessEqual ? CGAL::SMALLER : CGAL::LARGER));
  }
  for (int j = 0; j < in.columns; ++j) lp.set_c(j, in.cost[static_cast<size_t>(j)]);
  for (size_t j = 0; j < in.upper.size(); ++j)
    if (std::isfinite(in.upper[j])) lp.set_u(static_cast<int>(j), true, in.upper[j]);
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(kPricing);
  const Solution s = CGAL::solve_linear_program(lp, CGAL::Gmpzf(), options);
  if (s.is_infeasible() || s.is_unbounded()) return std::nullopt;
  return CGAL::to_double(s.objective_value());
}

}  // namespace pullbounds::solve
