// The fast solver equals the paper's Algorithm 1 (reference) within the sum of
// their tolerances: every MIT object, contact and class, and a few hundred
// random polygons, contacts and n-pods. In `make test` the MIT objects are
// discretised at 10 mm and each contact is checked at one rho, shifted from
// contact to contact by the golden ratio so that together they cover the
// circle (the reference is ~0.1 s per bound at 4 mm; its solves were a
// fifth of make test's test time at 2 rho per contact); `make verify` runs
// the full check: 4 mm and 21 rho per contact (PULLBOUNDS_VERIFY_GRID,
// PULLBOUNDS_VERIFY_RHO).
#include "config/config.h"
#include "geometry/discretize.h"
#include "model/object_model.h"
#include "solve/fast_solver.h"
#include "solve/reference_solver.h"
#include "support/bound_checks.h"
#include "support/random_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "support/solver_test_names.h"

namespace {
constexpr double kFastTol = 1e-10;
constexpr double kRefTol = 1e-7;

double grid_for_test() {
  const char* env = std::getenv("PULLBOUNDS_VERIFY_GRID");
  const double h = env ? std::atof(env) : 0.010;
  if (!(h >= 0.001 && h <= 0.05)) throw std::invalid_argument("PULLBOUNDS_VERIFY_GRID must be in [0.001, 0.05] m");
  return h;
}

int rho_per_contact(int default_count) {
  const char* env = std::getenv("PULLBOUNDS_VERIFY_RHO");
  const int n = env ? std::atoi(env) : default_count;
  if (n < 1 || n > 1000) throw std::invalid_argument("PULLBOUNDS_VERIFY_RHO must be in 1..1000");
  return n;
}

class MitObject : public ::testing::TestWithParam<std::string> {};

TEST_P(MitObject, FastEqualsReferenceForEveryContactAndClass) {
  static const pullbounds::config::Config cfg =
      pullbounds::config::load_config(std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/mit.yaml");
  const auto* spec = cfg.find_object(GetParam());
  ASSERT_NE(spec, nullptr);
  pullbounds::config::ObjectSpec coarse = *spec;
  coarse.grid_spacing = grid_for_test();
  coarse.peshkin.grid_spacing = 1.25 * coarse.grid_spacing;
  const auto model = pullbounds::model::build_model(coarse);
  int compared = 0, infeasible = 0;
  const int n_rho = rho_per_contact(1);
  for (size_t k = 0; k < coarse.contacts.size(); ++k)
    for (const auto& bc : cfg.classes) {
      const auto set = model.support_set(k, bc);
      ps::FastSolver fast(ps::FastOptions{kFastTol});
      const double shift = std::fmod(0.6180339887498949 * static_cast<double>(k + 1), 1.0);
      for (int i = 0; i < n_rho; ++i) {
        const double rho = -M_PI + 2 * M_PI * (i + shift) / n_rho;
        const auto f = fast.solve(set, rho);
        const auto r = ps::solve_reference(set, rho, ps::ReferenceOptions{kRefTol});
        ASSERT_TRUE(pt::SameInterval(f, r, kFastTol + kRefTol))
            << GetParam() << " contact " << k << " " << bc.to_string() << " rho " << rho;
        if (f.status == ps::BoundStatus::InfeasibleClass) ++infeasible;
        else ++compared;
      }
    }
  EXPECT_GT(compared, 0);
  RecordProperty("infeasible", infeasible);
}

INSTANTIATE_TEST_SUITE_P(Mit, MitObject,
                         ::testing::Values("rect1", "rect2", "rect3", "tri1", "tri2", "tri3", "ellip1", "ellip2",
                                           "ellip3", "hex", "butter"));

TEST(FastVsReference, RandomPolygonsAndContacts) {
  for (uint64_t seed = 0; seed < 240; ++seed) {
    const pt::RandomCase c = pt::random_case(20000 + seed, 40 + static_cast<int>(seed % 4) * 20);
    const pm::BoundClass classes[] = {{pm::ClassKind::Exact, 1.0},
                                      {pm::ClassKind::Fraction, 1.0},
                                      {pm::ClassKind::Fraction, 0.5},
                                      {pm::ClassKind::Fraction, 0.25},
                                      {pm::ClassKind::Peshkin, 1.0}};
    const auto& bc = classes[seed % 5];
    const auto set = pt::support_set(c, bc);
    const auto f = ps::FastSolver(ps::FastOptions{kFastTol}).solve(set, c.rho);
    if (bc.fraction == 1.0 && bc.kind == pm::ClassKind::Fraction) {
      // K_1 holds only the uniform distribution: a random CoP is not its mean.
      // (f = 1 is checked against the uniform root in solver_properties_test;
      // the exact LP cannot decide a one-point polytope given rounded data.)
      EXPECT_EQ(f.status, ps::BoundStatus::InfeasibleClass) << seed;
      continue;
    }
    const auto r = ps::solve_reference(set, c.rho, ps::ReferenceOptions{kRefTol});
    EXPECT_TRUE(pt::SameInterval(f, r, kFastTol + kRefTol)) << "seed " << seed << " " << bc.to_string();
  }
}

TEST(FastVsReference, RandomNpods) {
  const std::string text = R"(name: pods
rho: {count: 3}
classes: [exact]
objects:
  - {name: bi, count: 6, outline: {type: npod, feet: 2, seed: 1}, grid_spacing: 0.008, cop: {rule: centroid}, contacts: {rule: foot, foot: random}}
  - {name: tri, count: 6, outline: {type: npod, feet: 3, seed: 2}, grid_spacing: 0.008, cop: {rule: centroid}, contacts: {rule: foot, foot: random}}
  - {name: quad, count: 6, outline: {type: npod, feet: 4, seed: 3}, grid_spacing: 0.008, cop: {rule: centroid}, contacts: {rule: foot, foot: random}}
)";
  const auto cfg = pullbounds::config::parse_config(text, "pods.yaml");
  pullbounds::geometry::Random rng(4);
  for (const auto& spec : cfg.objects) {
    const auto model = pullbounds::model::build_model(spec);
    for (const pm::BoundClass bc : {pm::BoundClass{pm::ClassKind::Exact, 1.0}, pm::BoundClass{pm::ClassKind::Fraction, 0.5}}) {
      const auto set = model.support_set(0, bc);
      const double rho = rng.uniform(-M_PI, M_PI);
      const auto f = ps::FastSolver(ps::FastOptions{kFastTol}).solve(set, rho);
      const auto r = ps::solve_reference(set, rho, ps::ReferenceOptions{kRefTol});
      EXPECT_TRUE(pt::SameInterval(f, r, kFastTol + kRefTol)) << spec.name << " " << bc.to_string();
    }
  }
}
}  // namespace
