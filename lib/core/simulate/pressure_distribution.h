#pragma once
// One pressure distribution p over an object's support points x_1..x_N
// (body frame), the unknown that the bounds range over (docs/theory.md §3):
//
//   p >= 0, sum p = 1, sum p_i x_i = c (the CoP), and for class K_f also
//   p_i <= U = 1 / (f N).
//
// Distributions to simulate with (DistributionSpec):
// - uniform: the distribution of the class nearest to uniform (1/N each) in
//   the Euclidean norm: the projection of 1/N onto the affine set
//   {sum p = 1, sum p x = c} intersected with the box [0, U]^N, computed with
//   Dykstra's alternating projections. It is exactly uniform when the CoP is
//   the points' centroid; press-pull CoPs tilt it.
// - extreme:SEED: a vertex of the class polytope, the solution of the LP
//   min r.p with a random cost vector r (SplitMix64 stream from SEED). The
//   distributions that realise the bounds are of this kind.
// - random:SEED: an interior point: a random convex mixture (Dirichlet(1)
//   weights) of the uniform one and 8 extreme ones.
// The peshkin class is simulated with distributions of the exact class on
// the object's own points: a real object only presses where it touches the
// table, and each such distribution is one of the Peshkin disc's.
// Deterministic for a given spec; thread-safe (pure functions).

#include "geometry/polygon.h"

#include <cstdint>
#include <string>
#include <vector>

namespace pullbounds::simulate {

using geometry::Vec2;

struct DistributionSpec {
  enum class Kind { Uniform, Random, Extreme };
  Kind kind = Kind::Uniform;
  uint64_t seed = 0;
  // "uniform", "random:SEED", "extreme:SEED"; throws std::invalid_argument
  // naming the rule otherwise.
  static DistributionSpec parse(const std::string& text);
  std::string to_string() const;
};

struct ClassConstraints {
  Vec2 cop = Vec2::Zero();  // body frame, m
  double mass_cap = 0;      // U; +inf for exact and peshkin
};

// The constraints of a table class key ("exact", "fraction_F", "peshkin") for
// an object with `n_points` support points; throws std::invalid_argument for
// an unknown key.
ClassConstraints class_constraints(const std::string& class_key, const Vec2& cop, size_t n_points);

struct PressureDistribution {
  std::vector<double> p;  // one weight per support point, sums to 1
};

// Throws pullbounds::EmptyClassError (pullbounds/table.h) when the class
// admits no distribution with this CoP (the class is empty, docs/theory.md §3).
PressureDistribution make_distribution(const std::vector<Vec2>& support, const ClassConstraints& constraints,
                                       const DistributionSpec& spec);

// The vertex of the class polytope minimising cost . p (cost: one entry per
// support point), e.g. cost_i = -g(x_i; omega) gives the distribution with
// the largest moment at omega, the one that realises a bound. Throws
// EmptyClassError when the class is empty, std::runtime_error when the LP fails.
PressureDistribution extreme_distribution(const std::vector<Vec2>& support, const ClassConstraints& constraints,
                                          const std::vector<double>& cost);

// How far p is from satisfying the constraints (all >= 0; 0 = exact).
struct ConstraintResiduals {
  double sum = 0;        // |sum p - 1|
  double cop = 0;        // |sum p x - c|, m
  double negative = 0;   // max(0, -min p)
  double over_cap = 0;   // max(0, max p - U)
  bool within(double tol_mass, double tol_metres) const {
    return sum <= tol_mass && negative <= tol_mass && over_cap <= tol_mass && cop <= tol_metres;
  }
};
ConstraintResiduals residuals(const std::vector<Vec2>& support, const ClassConstraints& constraints,
                              const PressureDistribution& d);

}  // namespace pullbounds::simulate
