#include "support/cor_oracle.h"

#include "geometry/polygon.h"
#include "lp/exact_lp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pullbounds::testing {

namespace {
constexpr double kCopSlack = 1e-13;
}  // namespace

CorOracle::CorOracle(const mechanics::SupportSet& set, double rho) : set_(set) {
  frame_ = mechanics::contact_frame(set.contact, set.cop, rho);
  for (const geometry::Vec2& p : set.points) {
    const geometry::Vec2 q = frame_.to_frame(p);
    x1_.push_back(q.x());
    x2_.push_back(q.y());
  }
  // The CoP at angle -pi/2 + rho from the contact (docs/theory.md §2), snapped to the
  // pull line where sin(rho) is a rounding of 0, as the problem is posed.
  const double d = (set.cop - set.contact).norm();
  const double s = std::sin(rho);
  cx_ = std::abs(s) <= 1e-15 ? 0.0 : d * s;
  cy_ = -d * std::cos(rho);
  wend_ = cx_ == 0.0 ? 0.0 : -2.0 * cx_ / (cx_ * cx_ + cy_ * cy_);
}

std::optional<double> CorOracle::extreme(double omega, bool maximise) const {
  const size_t n = x1_.size();
  solve::ExactLp lp;
  const double sign = maximise ? -1.0 : 1.0;
  std::vector<double> x(x1_), y(x2_);
  for (size_t i = 0; i < n; ++i) {
    // g = -(x1 + omega |x|^2) / |v|, |v|^2 = (1 + omega x1)^2 + (omega x2)^2;
    // 0 at the COR itself, whose set-valued moment the COR columns carry.
    const double v1 = 1.0 + omega * x1_[i], v2 = omega * x2_[i];
    const double speed = std::sqrt(v1 * v1 + v2 * v2);
    const double g = speed < 1e-12 ? 0.0 : -(x1_[i] + omega * (x1_[i] * x1_[i] + x2_[i] * x2_[i])) / speed;
    lp.cost.push_back(sign * g);
  }
  if (omega != 0.0) {
    const double xr = -1.0 / omega;
    const geometry::Vec2 cor = frame_.to_body(geometry::Vec2(xr, 0.0));
    if (closed_ ? geometry::on_or_inside(set_.cor_region, cor, 1e-12) : geometry::contains(set_.cor_region, cor)) {
      for (double s : {-1.0, 1.0}) {
        x.push_back(xr);
        y.push_back(0.0);
        lp.cost.push_back(sign * s * std::abs(xr));
      }
    }
  }
  lp.columns = static_cast<int>(x.size());
  if (std::isfinite(set_.mass_cap)) lp.upper.assign(x.size(), set_.mass_cap);
  // The CoP rows exact; where that is infeasible, within kCopSlack of the
  // CoP (relative to the object's reach): a CoP on the outline or on a
  // support point rotated into the frame can round off the points' hull in
  // exact arithmetic. A relaxation: it can only report more omegas feasible.
  double reach = 0.0;
  for (size_t i = 0; i < n; ++i) reach = std::max(reach, std::hypot(x1_[i], x2_[i]));
  for (double slack : {0.0, kCopSlack * reach}) {
    lp.rows.clear();
    solve::ExactLp::Row mass;
    for (int j = 0; j < lp.columns; ++j) mass.entries.push_back({j, 1.0});
    mass.rhs = 1.0;
    lp.rows.push_back(mass);
    for (int axis = 0; axis < 2; ++axis)
      for (int bound = 0; bound < 2; ++bound) {
        solve::ExactLp::Row row;
        for (int j = 0; j < lp.columns; ++j)
          row.entries.push_back({j, axis == 0 ? x[static_cast<size_t>(j)] : y[static_cast<size_t>(j)]});
        const double c = axis == 0 ? cx_ : cy_;
        row.relation = bound == 0 ? solve::ExactLp::Relation::GreaterEqual : solve::ExactLp::Relation::LessEqual;
        row.rhs = bound == 0 ? c - slack : c + slack;
        lp.rows.push_back(row);
      }
    if (const std::optional<double> v = solve::solve_exact_lp(lp)) return sign * *v;
  }
  return std::nullopt;
}

}  // namespace pullbounds::testing
