#include "solve/omega_cover.h"

#include "mechanics/moment.h"
#include "solve/cor_breakpoints.h"
#include "lp/weak_dual_bound.h"
#include "pullbounds_internal/option_rules.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds::solve {
namespace {

constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2;  // u = 2^-53
constexpr double kInf = std::numeric_limits<double>::infinity();
// Four COR columns: moment -R_max and +R_min at each end of the COR segment.
constexpr int kCoverCorColumns = 4;
// Below this computed speed moment() returns 0 by convention (a point at the
// COR), so only |g| <= r bounds the true moment; at or above it the rounding
// bound of the header holds for any computed speed (it has s in the
// denominator). A larger floor would throw away a support point's moment
// wherever the COR passes near it, a zeroth-order slack no interval closes.
constexpr double kCoverSpeedFloor = mechanics::kCorSpeedEpsilon;
// The edge test's margins (scaled frame, coordinates O(1)): an edge within
// kAxisMargin of the x-axis counts as touching it; a crossing abscissa is
// widened by kCrossingMargin times the coordinates' size and the edge's run
// over rise (the frame transform rounds each coordinate by a few u of the
// vertex's size, the crossing formula adds a few more, and both are
// amplified by run / rise; 64 u covers them with room); an edge flatter than
// kFlatEdgeSlope (rise over length) is taken with its whole x-extent.
constexpr double kAxisMargin = 1e-12;
constexpr double kCrossingMargin = 64.0 * kUnit;
constexpr double kFlatEdgeSlope = 1e-6;
// Interval growth after a proof, and the cut after a failure.
constexpr double kGrowth = 2.0;
constexpr double kCut = 0.25;
// The first COR-inside interval next to a root, in tolerances.
constexpr double kFirstWidth = 4.0;

// Lower bounds of sign g(x_j; w) for the true moments (see the header):
// sign = +1 gives g's lower bounds, -1 the negated upper bounds. The loop is
// branch-free (selects), one clone per vector width as the solvers' moment
// passes (this file is compiled with their flags: no FMA, no errno).
__attribute__((target_clones("avx512f", "avx2", "default")))
void enclosure_pass(const double* x1, const double* x2, int n, double w, double sign, double* cost) {
  for (int j = 0; j < n; ++j) {
    const double g = mechanics::moment(x1[j], x2[j], w).g;
    const double r = std::sqrt(x1[j] * x1[j] + x2[j] * x2[j]) * (1.0 + 4.0 * kUnit);
    const double v1 = -w * x2[j], v2 = 1.0 + w * x1[j];
    const double s = std::sqrt(v1 * v1 + v2 * v2);
    const bool slow = !(s >= kCoverSpeedFloor);  // moment() returned 0: |g| <= r alone
    const double sd = slow ? 1.0 : s;
    const double delta = 32.0 * kUnit * r * (1.0 + (1.0 + std::abs(w) * r) / sd);
    const double oriented = sign * g - delta;  // sign g less its rounding bound
    cost[j] = slow ? -r : std::max(oriented, -r);
  }
}

}  // namespace

std::vector<std::string> CoverOptions::validate() const {
  options::Rules r("CoverOptions");
  r.check(tolerance >= 1e-14 && tolerance <= 1.0, "tolerance", tolerance, "must be in [1e-14, 1] rad/m");
  r.check(max_lps >= 1 && max_lps <= 100000000, "max_lps", max_lps, "must be in 1..1e8");
  r.check(max_root_evaluations >= 1 && max_root_evaluations <= 100000, "max_root_evaluations",
          max_root_evaluations, "must be in 1..100000");
  return r.take();
}

// The point problem of FastSolver and the reference solver (see the header).
class PointProblem final : public CoverProblem {
 public:
  // Re-targets the problem at fp, keeping the buffers; eval_lp (optional)
  // solves the evaluations and the COR-free relaxations, which have the
  // point LP's columns (n points, then the two COR columns): the caller's
  // LP, warm at its root, needs a pivot or two for them.
  void reset(const FrameProblem& fp, ThreeRowSimplex* eval_lp) {
    fp_ = &fp;
    eval_lp_ = eval_lp ? eval_lp : &own_lp_;
    const double L = fp.scale;
    edges_.clear();
    for (const auto& poly : fp.set->cor_region) {
      const auto& v = poly.vertices;
      for (size_t i = 0, n = v.size(); i < n; ++i) {
        const geometry::Vec2 p = fp.frame.to_frame(v[i]), q = fp.frame.to_frame(v[(i + 1) % n]);
        edges_.insert(edges_.end(), {p.x() / L, p.y() / L, q.x() / L, q.y() / L});
      }
    }
    const size_t n = fp.x1.size(), cols = n + kCoverCorColumns;
    x_.resize(cols);
    y_.resize(cols);
    cap_.assign(cols, fp.mass_cap);
    cost_.resize(cols);
    dcost_.resize(cols);
    std::copy(fp.x1.begin(), fp.x1.end(), x_.begin());
    std::copy(fp.x2.begin(), fp.x2.end(), y_.begin());
  }

  ThreeRowSimplex* point_lp() override { return eval_lp_; }

  bool cor_may_be_inside(double a, double b) const override {
    // The COR's abscissa over [a, b] (scaled, one sign): x_r = -1/w is
    // monotone on each side of 0; an end at 0 puts it at infinity.
    const double p = a == 0.0 ? -std::copysign(kInf, b) : -1.0 / a;
    const double q = b == 0.0 ? -std::copysign(kInf, a) : -1.0 / b;
    double s0 = std::min(p, q), s1 = std::max(p, q);
    s0 -= 4.0 * kUnit * std::abs(s0);
    s1 += 4.0 * kUnit * std::abs(s1);
    for (size_t e = 0; e + 3 < edges_.size(); e += 4) {
      const double px = edges_[e], py = edges_[e + 1], qx = edges_[e + 2], qy = edges_[e + 3];
      const double ylo = std::min(py, qy), yhi = std::max(py, qy);
      if (ylo > kAxisMargin || yhi < -kAxisMargin) continue;  // the edge does not reach the axis
      const double len = std::hypot(qx - px, qy - py);
      const double size = 1.0 + std::abs(px) + std::abs(qx) + std::abs(py) + std::abs(qy);
      double xlo, xhi;
      if (yhi - ylo > kFlatEdgeSlope * len) {
        // The crossing abscissa, with the rounding of the frame transform and
        // of this formula, amplified by the edge's run over rise.
        const double t = px + (0.0 - py) * (qx - px) / (qy - py);
        const double m = kCrossingMargin * size * (1.0 + std::abs(qx - px) / (yhi - ylo));
        xlo = t - m;
        xhi = t + m;
      } else {
        const double m = kCrossingMargin * size;
        xlo = std::min(px, qx) - m;
        xhi = std::max(px, qx) + m;
      }
      if (xhi >= s0 && xlo <= s1) return true;  // the boundary may cross S
    }
    if (!std::isfinite(s0) || !std::isfinite(s1)) return false;  // S reaches infinity: outside
    const double mid = 0.5 * (s0 + s1) * fp_->scale;
    return geometry::contains(fp_->set->cor_region, fp_->frame.to_body(geometry::Vec2(mid, 0.0)));
  }

  bool relaxation(RootEnd which, double a, double b, Relaxation& out) override {
    const FrameProblem& fp = *fp_;
    const int n = fp.size();
    // Lower: costs lower bounds of g_i(b); upper: of -g_i(a) (see the header).
    if (which == RootEnd::Lower)
      enclosure_pass(fp.x1.data(), fp.x2.data(), n, b, 1.0, cost_.data());
    else
      enclosure_pass(fp.x1.data(), fp.x2.data(), n, a, -1.0, cost_.data());
    const bool cor = cor_may_be_inside(a, b);
    if (cor && (a == 0.0 || b == 0.0)) return false;  // R unbounded: nothing to prove with
    for (int k = 0; k < kCoverCorColumns; ++k) cap_[n + k] = 0.0;
    double range = 0.0;
    if (cor) {
      const double pa = -1.0 / a, pb = -1.0 / b;  // finite: the caller keeps 0 outside
      const double lo_end = std::min(pa, pb), hi_end = std::max(pa, pb);
      const double ends[2] = {lo_end - 4.0 * kUnit * std::abs(lo_end), hi_end + 4.0 * kUnit * std::abs(hi_end)};
      int k = n;
      if (!std::isfinite(fp.mass_cap)) {
        // Uncapped: each COR column's (position, moment) is (x_r, -|x_r|) or
        // (x_r, +|x_r|), both linear in x_r on one side of 0, so the column at
        // any omega of I is a convex combination of itself at a and at b,
        // moment included: four columns, no slack. Rounding: the ends are
        // rounded outwards along the segment and their moments down.
        for (double e : ends) {
          const double R = std::abs(e);
          for (double c : {-R * (1.0 + 4.0 * kUnit), R * (1.0 - 4.0 * kUnit)}) {
            x_[k] = e;
            y_[k] = 0.0;
            cap_[k] = fp.mass_cap;
            cost_[k] = c;
            ++k;
          }
        }
      } else {
        // Capped: four columns of cap U would let 2U sit on each sign, a slack
        // that does not vanish with |I|. Instead the two columns stay at one end
        // with moments -R_max and +R_min, and the CoP's x-row is ranged by what
        // the mass q- + q+ <= min(1, 2U) can shift over the segment (docs/theory.md §9's
        // ranged rows, over omega instead of rho).
        const double Rmax = std::max(std::abs(ends[0]), std::abs(ends[1])) * (1.0 + 4.0 * kUnit);
        const double Rmin = std::min(std::abs(ends[0]), std::abs(ends[1])) * (1.0 - 4.0 * kUnit);
        for (double c : {-Rmax, Rmin}) {
          x_[k] = ends[0];
          y_[k] = 0.0;
          cap_[k] = fp.mass_cap;
          cost_[k] = c;
          ++k;
        }
        range = std::min(1.0, 2.0 * fp.mass_cap) * (ends[1] - ends[0]) * (1.0 + 4.0 * kUnit);
      }
    }
    // Without the COR columns the relaxation has the point LP's layout.
  out.point_layout = !cor;
  out.columns = ThreeRowSimplex::Columns{x_.data(), y_.data(), cap_.data(), cor ? n + kCoverCorColumns : n + 2, range,
                                         0.0};
    out.columns.caps =
        std::isfinite(fp.mass_cap) ? ThreeRowSimplex::Columns::Caps::Boxed : ThreeRowSimplex::Columns::Caps::Open;
    out.cost = cost_.data();
    out.rhs = Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2);
    return true;
  }

  RootEval evaluate(RootEnd which, double w) override {
    // The point problem at w as the solvers pose it (docs/theory.md §3): F = m_min for
    // the lower end, m_max for the upper, the two COR columns while the COR
    // is inside (FrameProblem::cor_inside), with the envelope derivative.
    const FrameProblem& fp = *fp_;
    const int n = fp.size();
    const double sign = which == RootEnd::Lower ? 1.0 : -1.0;
    for (int i = 0; i < n; ++i) {
      const mechanics::MomentValue m = mechanics::moment(fp.x1[i], fp.x2[i], w);
      cost_[i] = sign * m.g;
      dcost_[i] = sign * m.dg;
    }
    const double dxr = load_cor_columns(fp, w, sign, x_.data(), y_.data(), cap_.data(), cost_.data(), dcost_.data());
    ThreeRowSimplex::Columns cols{x_.data(), y_.data(), cap_.data(), n + 2};
    cols.caps = std::isfinite(fp.mass_cap) ? ThreeRowSimplex::Columns::Caps::Boxed : ThreeRowSimplex::Columns::Caps::Open;
    const auto status = eval_lp_->solve(cols, cost_.data(), Eigen::Vector3d(1.0, fp.cop_x1, fp.cop_x2), dcost_.data());
    if (status == ThreeRowSimplex::Status::Infeasible) return {false, true, 0.0, 0.0};
    if (status != ThreeRowSimplex::Status::Optimal) return {false, false, 0.0, 0.0};
    double d = eval_lp_->second_dot();
    if (dxr != 0.0) d -= eval_lp_->duals()[1] * dxr * (eval_lp_->value(n) + eval_lp_->value(n + 1));
    return {true, false, sign * eval_lp_->objective(), sign * d};
  }

 private:
  const FrameProblem* fp_ = nullptr;
  // The region's edges in the scaled frame (x0, y0, x1, y1 per edge).
  std::vector<double> edges_;
  std::vector<double> x_, y_, cap_, cost_, dcost_;
  ThreeRowSimplex own_lp_;
  ThreeRowSimplex* eval_lp_ = &own_lp_;
};

bool CoverProver::prove(CoverProblem& problem, RootEnd which, double a, double b, int& lps, int& certified) {
  CoverProblem::Relaxation r;
  if (!problem.relaxation(which, a, b, r)) return false;
  if (have_duals && weak_dual_bound(r.columns, r.cost, r.rhs, duals).proves_positive()) {
    ++certified;
    return true;
  }
  ++lps;
  ThreeRowSimplex& solver = r.point_layout && problem.point_lp() ? *problem.point_lp() : lp;
  if (solver.solve(r.columns, r.cost, r.rhs) != ThreeRowSimplex::Status::Optimal) return false;
  duals = solver.duals();
  have_duals = true;
  return weak_dual_bound(r.columns, r.cost, r.rhs, duals).proves_positive();
}

CoverResult cover_beyond(CoverProblem& problem, CoverProver& prover, RootEnd which, double root, double end,
                         const std::vector<double>& jumps, double tolerance, const CoverOptions& options) {
  CoverResult out;
  // Steps below a few ulps of the range would not move the frontier.
  const double tol = attainable_tolerance(tolerance, root, end);
  const bool lower = which == RootEnd::Lower;
  const double E = end;
  const double dir = lower ? -1.0 : 1.0;
  // F's infeasible sign: m_min > 0 (lower), m_max < 0 (upper).
  auto infeasible_sign = [&](double value) { return lower ? value > 0.0 : value < 0.0; };
  auto evaluate = [&](double w) {
    ++out.lps;
    return problem.evaluate(which, w);
  };
  auto prove = [&](double p, double q) { return prover.prove(problem, which, std::min(p, q), std::max(p, q), out.lps, out.certified); };
  // The frontier x: everything between the bound and x is settled (proven
  // infeasible, or stepped over by moving the bound); the bound moves only
  // with a step over an unprovable stretch or a root found beyond x.
  double x = lower ? std::max(root, E) : std::min(root, E);
  double bound = x;
  double h = kFirstWidth * tol;        // COR-inside intervals grow from here
  double skip = kStraddleShare * tol;  // the next step over an unprovable stretch
  auto step_over = [&]() {
    ++out.skips;
    x = bound = lower ? std::max(E, x - skip) : std::min(E, x + skip);
    h = skip;
    skip *= kGrowth;
  };
  auto give_up = [&](const std::string& why) {
    out.proven = false;
    out.end = E;  // the range's end: valid whatever the rest of the range holds
    out.message = why;
    return out;
  };
  while (dir * (E - x) > 0.0) {
    if (out.lps >= options.max_lps) return give_up("covering: work limit reached");
    double far = std::abs(E - x) <= h ? E : x + dir * h;
    if (!problem.cor_may_be_inside(std::min(x, far), std::max(x, far))) {
      // COR-free: the relaxation is the problem at x whatever the length, so
      // take the whole COR-free stretch (up to the next jump, or E) and, if
      // it fails, step over: F is within rounding of 0 at x.
      double next = E;
      for (double j : jumps)
        if (dir * (j - far) > 0.0 && dir * (j - next) < 0.0) next = j;
      const double stretch = next == E ? E : next - dir * kStraddleShare * tol;
      if (dir * (stretch - far) > 0.0 && !problem.cor_may_be_inside(std::min(x, stretch), std::max(x, stretch)))
        far = stretch;
      if (prove(x, far)) {
        ++out.intervals;
        h = std::max(h, std::abs(far - x)) * kGrowth;
        x = far;
        skip = kStraddleShare * tol;
      } else {
        step_over();
      }
      continue;
    }
    if (prove(x, far)) {
      ++out.intervals;
      x = far;
      h *= kGrowth;
      skip = kStraddleShare * tol;
      continue;
    }
    const RootEval at_far = evaluate(far);
    if (at_far.ok && !infeasible_sign(at_far.value)) {
      // A feasible-sign omega beyond the frontier: the bound moves outwards,
      // to a sign change in [E, far] (E itself is always valid).
      RootSearch search;
      search.tolerance = tol;
      search.max_evaluations = options.max_root_evaluations;
      search.clamp_to_bracket = true;
      search.jumps = jumps.data();
      search.jump_count = static_cast<int>(jumps.size());
      auto eval = [&](double w) { return evaluate(w); };
      int evaluations = 0;
      const RootOutcome r =
          lower ? find_monotone_root(eval, RootEnd::Lower, E, far, false, true, NAN, search, evaluations)
                : find_monotone_root(eval, RootEnd::Upper, far, E, true, false, NAN, search, evaluations);
      if (r.status != BoundStatus::Ok) return give_up("covering: " + r.message);
      ++out.moves;
      x = bound = lower ? std::max(r.root, E) : std::min(r.root, E);
      h = kFirstWidth * tol;
      skip = kStraddleShare * tol;
      continue;
    }
    const double width = std::abs(far - x);
    if (width > kStraddleShare * tol) {
      h = kCut * width;
      continue;
    }
    // Next to a root F is within rounding of 0 and nothing proves its strict
    // sign on [x - h, x) for any h: step over (see the header).
    step_over();
  }
  out.end = bound;
  return out;
}

OmegaCover::OmegaCover(const CoverOptions& options) : options_(options), problem_(std::make_unique<PointProblem>()) {
  if (const auto broken = options.validate(); !broken.empty()) throw std::invalid_argument(options::joined(broken));
}

OmegaCover::~OmegaCover() = default;
OmegaCover::OmegaCover(OmegaCover&&) noexcept = default;
OmegaCover& OmegaCover::operator=(OmegaCover&&) noexcept = default;

CoverResult OmegaCover::cover(const FrameProblem& fp, RootEnd which, double root, const Eigen::Vector3d* duals,
                              ThreeRowSimplex* point_lp) {
  PointProblem& problem = *problem_;
  problem.reset(fp, point_lp);
  prover_.have_duals = duals != nullptr;
  if (duals) prover_.duals = *duals;
  const double L = fp.scale;
  const double wend = fp.bracket_end() * L;
  const double A = std::min(0.0, wend), B = std::max(0.0, wend);
  std::vector<double> jumps = cor_breakpoints(fp, A / L, B / L);
  for (double& j : jumps) j *= L;
  const double r = std::clamp(root * L, A, B);
  CoverResult out = cover_beyond(problem, prover_, which, r, which == RootEnd::Lower ? A : B, jumps,
                                 options_.tolerance * L, options_);
  out.end /= L;
  return out;
}

bool OmegaCover::prove_interval(const FrameProblem& fp, RootEnd which, double a, double b) {
  PointProblem problem;
  problem.reset(fp, nullptr);
  CoverProver fresh;
  int lps = 0, certified = 0;
  return fresh.prove(problem, which, a, b, lps, certified);
}

}  // namespace pullbounds::solve
