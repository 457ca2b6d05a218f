#include "simulate/pressure_distribution.h"

#include "geometry/random.h"
#include "mechanics/bound_class.h"
#include "lp/three_row_simplex.h"
#include "pullbounds/table.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds::simulate {

DistributionSpec DistributionSpec::parse(const std::string& text) {
  DistributionSpec s;
  if (text == "uniform") return s;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (colon == std::string::npos || (kind != "random" && kind != "extreme"))
    throw std::invalid_argument("'" + text + "': expected uniform, random:SEED or extreme:SEED");
  const std::string digits = text.substr(colon + 1);
  if (digits.empty() || digits.size() > 19 || digits.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("'" + text + "': SEED must be a non-negative integer below 10^19");
  s.kind = kind == "random" ? Kind::Random : Kind::Extreme;
  s.seed = std::stoull(digits);
  return s;
}

std::string DistributionSpec::to_string() const {
  switch (kind) {
    case Kind::Uniform: return "uniform";
    case Kind::Random: return "random:" + std::to_string(seed);
    case Kind::Extreme: return "extreme:" + std::to_string(seed);
  }
  return "?";
}

ClassConstraints class_constraints(const std::string& class_key, const Vec2& cop, size_t n_points) {
  // parse_bound_class takes both spellings (fraction:F and the table key fraction_F).
  const mechanics::BoundClass bc = mechanics::parse_bound_class(class_key);
  if (n_points == 0) throw std::invalid_argument("no support points");
  ClassConstraints c;
  c.cop = cop;
  c.mass_cap = bc.kind == mechanics::ClassKind::Fraction ? 1.0 / (bc.fraction * static_cast<double>(n_points))
                                                          : std::numeric_limits<double>::infinity();
  return c;
}

namespace {

// The data in the frame the simplex wants: centred on the CoP, scaled to O(1).
struct Scaled {
  std::vector<double> x, y;
  double scale = 1.0;
};

Scaled scaled(const std::vector<Vec2>& support, const Vec2& cop) {
  Scaled s;
  double r = 0.0;
  for (const Vec2& p : support) r = std::max(r, (p - cop).norm());
  s.scale = r > 0.0 ? 1.0 / r : 1.0;
  for (const Vec2& p : support) {
    s.x.push_back((p.x() - cop.x()) * s.scale);
    s.y.push_back((p.y() - cop.y()) * s.scale);
  }
  return s;
}

PressureDistribution extreme(const Scaled& s, double cap, const std::vector<double>& cost) {
  const int n = static_cast<int>(s.x.size());
  std::vector<double> upper(static_cast<size_t>(n), cap);
  solve::ThreeRowSimplex lp;
  const auto status = lp.solve({s.x.data(), s.y.data(), upper.data(), n}, cost.data(), Eigen::Vector3d(1.0, 0.0, 0.0));
  if (status == solve::ThreeRowSimplex::Status::Infeasible)
    throw EmptyClassError("no distribution of the class has this CoP (LP: infeasible)");
  if (status != solve::ThreeRowSimplex::Status::Optimal)
    throw std::runtime_error(std::string("pressure distribution: LP ") + solve::to_string(status));
  PressureDistribution d;
  d.p.assign(static_cast<size_t>(n), 0.0);
  for (const auto& e : lp.support()) d.p[static_cast<size_t>(e.column)] = std::clamp(e.value, 0.0, cap);
  return d;
}

PressureDistribution extreme(const Scaled& s, double cap, geometry::Random& rng) {
  std::vector<double> cost(s.x.size());
  for (double& c : cost) c = rng.uniform(-1.0, 1.0);
  return extreme(s, cap, cost);
}

// Euclidean projection of 1/N onto {A p = b} intersected with [0, cap]^N by
// Dykstra's algorithm (the affine set needs no correction term). A = [1; x; y]
// in the scaled frame, b = (1, 0, 0).
PressureDistribution nearest_uniform(const Scaled& s, double cap) {
  const size_t n = s.x.size();
  Eigen::Matrix<double, 3, Eigen::Dynamic> A(3, static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) A.col(static_cast<Eigen::Index>(i)) << 1.0, s.x[i], s.y[i];
  const Eigen::Matrix3d gram = A * A.transpose();
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(gram);
  const Eigen::Vector3d b(1.0, 0.0, 0.0);
  auto project_affine = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return v - A.transpose() * ldlt.solve(A * v - b);
  };
  Eigen::VectorXd x = project_affine(Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), 1.0 / n));
  Eigen::VectorXd inc = Eigen::VectorXd::Zero(x.size());
  const double tol = 1e-14;
  for (int it = 0; it < 20000; ++it) {
    double outside = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) outside = std::max({outside, -x[i], x[i] - cap});
    if (outside <= tol) break;
    const Eigen::VectorXd y = (x + inc).cwiseMax(0.0).cwiseMin(cap);
    inc += x - y;
    x = project_affine(y);
  }
  PressureDistribution d;
  d.p.resize(n);
  for (size_t i = 0; i < n; ++i) d.p[i] = std::clamp(x[static_cast<Eigen::Index>(i)], 0.0, cap);
  return d;
}

}  // namespace

PressureDistribution make_distribution(const std::vector<Vec2>& support, const ClassConstraints& constraints,
                                       const DistributionSpec& spec) {
  if (support.empty()) throw std::invalid_argument("no support points");
  if (!(constraints.mass_cap > 0.0)) throw std::invalid_argument("mass cap must be > 0");
  const Scaled s = scaled(support, constraints.cop);
  geometry::Random rng(geometry::derive_seed(spec.seed, 0x5157u));
  PressureDistribution d;
  switch (spec.kind) {
    case DistributionSpec::Kind::Extreme: d = extreme(s, constraints.mass_cap, rng); break;
    case DistributionSpec::Kind::Uniform: d = nearest_uniform(s, constraints.mass_cap); break;
    case DistributionSpec::Kind::Random: {
      // Fails first (with the LP's message) if the class is empty.
      std::vector<PressureDistribution> parts;
      for (int k = 0; k < 8; ++k) parts.push_back(extreme(s, constraints.mass_cap, rng));
      parts.push_back(nearest_uniform(s, constraints.mass_cap));
      std::vector<double> w;
      double total = 0.0;
      for (size_t k = 0; k < parts.size(); ++k) {
        w.push_back(-std::log(1.0 - rng.uniform()));  // Exp(1): normalised, Dirichlet(1)
        total += w.back();
      }
      d.p.assign(support.size(), 0.0);
      for (size_t k = 0; k < parts.size(); ++k)
        for (size_t i = 0; i < support.size(); ++i) d.p[i] += (w[k] / total) * parts[k].p[i];
      break;
    }
  }
  const ConstraintResiduals r = residuals(support, constraints, d);
  if (!r.within(1e-9, 1e-9))
    throw EmptyClassError("no distribution of the class has this CoP (closest found misses it by " +
                             std::to_string(r.cop) + " m)");
  return d;
}

PressureDistribution extreme_distribution(const std::vector<Vec2>& support, const ClassConstraints& constraints,
                                          const std::vector<double>& cost) {
  if (support.empty() || cost.size() != support.size())
    throw std::invalid_argument("extreme_distribution: one cost per support point");
  return extreme(scaled(support, constraints.cop), constraints.mass_cap, cost);
}

ConstraintResiduals residuals(const std::vector<Vec2>& support, const ClassConstraints& c,
                              const PressureDistribution& d) {
  ConstraintResiduals r;
  double total = 0.0;
  Vec2 moment = Vec2::Zero();
  for (size_t i = 0; i < support.size() && i < d.p.size(); ++i) {
    total += d.p[i];
    moment += d.p[i] * support[i];
    r.negative = std::max(r.negative, -d.p[i]);
    r.over_cap = std::max(r.over_cap, d.p[i] - c.mass_cap);
  }
  r.sum = std::abs(total - 1.0);
  r.cop = d.p.size() == support.size() ? (moment - c.cop).norm() : std::numeric_limits<double>::infinity();
  return r;
}

}  // namespace pullbounds::simulate
