// ThreeRowSimplex against exhaustive vertex enumeration on small problems.
#include "geometry/random.h"
#include "lp/three_row_simplex.h"
#include "lp/weak_dual_bound.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <array>
#include <algorithm>
#include <functional>

using pullbounds::solve::ThreeRowSimplex;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Problem {
  std::vector<double> x, y, u, c;
  Eigen::Vector3d b;
};

// Minimum over every vertex candidate: up to three free columns solved by
// least squares, every other column at 0 or at its (finite) upper bound.
std::optional<double> brute_force(const Problem& p) {
  const int n = static_cast<int>(p.x.size());
  std::optional<double> best;
  auto col = [&](int j) { return Eigen::Vector3d(1.0, p.x[j], p.y[j]); };
  std::vector<int> free;
  std::function<void(int)> choose = [&](int start) {
    // Evaluate this free set with all bound assignments of the others.
    std::vector<int> others;
    for (int j = 0; j < n; ++j)
      if (std::find(free.begin(), free.end(), j) == free.end()) others.push_back(j);
    std::vector<int> at_upper_choices;
    const int m = static_cast<int>(others.size());
    for (long mask = 0; mask < (1L << m); ++mask) {
      bool ok = true;
      Eigen::Vector3d rhs = p.b;
      double obj = 0;
      for (int k = 0; k < m && ok; ++k)
        if (mask >> k & 1) {
          if (!std::isfinite(p.u[others[k]])) ok = false;
          rhs -= p.u[others[k]] * col(others[k]);
          obj += p.c[others[k]] * p.u[others[k]];
        }
      if (!ok) continue;
      Eigen::MatrixXd A(3, free.size());
      for (size_t k = 0; k < free.size(); ++k) A.col(k) = col(free[k]);
      Eigen::VectorXd z = free.empty() ? Eigen::VectorXd() : Eigen::VectorXd(A.colPivHouseholderQr().solve(rhs));
      const Eigen::Vector3d resid = (free.empty() ? rhs : Eigen::Vector3d(rhs - A * z));
      if (resid.norm() > 1e-10) continue;
      for (size_t k = 0; k < free.size() && ok; ++k) {
        if (z[k] < -1e-10 || z[k] > p.u[free[k]] + 1e-10) ok = false;
        obj += p.c[free[k]] * z[k];
      }
      if (ok && (!best || obj < *best)) best = obj;
    }
    if (free.size() == 3) return;
    for (int j = start; j < n; ++j) {
      free.push_back(j);
      choose(j + 1);
      free.pop_back();
    }
  };
  choose(0);
  return best;
}

Problem random_problem(pullbounds::geometry::Random& rng, int n, bool capped, bool degenerate) {
  Problem p;
  for (int j = 0; j < n; ++j) {
    p.x.push_back(rng.uniform(-1, 1));
    p.y.push_back(degenerate && j % 3 == 0 ? p.x.back() * 0.5 : rng.uniform(-1, 1));
    if (degenerate && j == n - 1) {  // a duplicate point
      p.x.back() = p.x[0];
      p.y.back() = p.y[0];
    }
    p.c.push_back(rng.uniform(-1, 1));
    p.u.push_back(capped ? 1.0 / (0.6 * n) : kInf);
  }
  // b = a random convex combination (feasible for the uncapped class).
  Eigen::Vector3d b(1, 0, 0);
  double total = 0;
  std::vector<double> w(n);
  for (int j = 0; j < n; ++j) total += (w[j] = rng.uniform());
  for (int j = 0; j < n; ++j) {
    b[1] += w[j] / total * p.x[j];
    b[2] += w[j] / total * p.y[j];
  }
  p.b = b;
  return p;
}
}  // namespace

TEST(ThreeRowSimplex, MatchesVertexEnumeration) {
  pullbounds::geometry::Random rng(7);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 4 + trial % 5;
    const Problem p = random_problem(rng, n, trial % 2 == 1, trial % 4 >= 2);
    ThreeRowSimplex lp;
    const auto status = lp.solve({p.x.data(), p.y.data(), p.u.data(), n}, p.c.data(), p.b);
    const auto expected = brute_force(p);
    if (!expected) {
      EXPECT_EQ(status, ThreeRowSimplex::Status::Infeasible) << trial;
      ++infeasible;
      continue;
    }
    ++feasible;
    ASSERT_EQ(status, ThreeRowSimplex::Status::Optimal) << trial;
    EXPECT_NEAR(lp.objective(), *expected, 1e-9) << trial;
    // The reported support reproduces the constraints.
    Eigen::Vector3d ap = Eigen::Vector3d::Zero();
    for (const auto& e : lp.support()) {
      EXPECT_GE(e.value, 0.0);
      EXPECT_LE(e.value, p.u[e.column] + 1e-12);
      ap += e.value * Eigen::Vector3d(1, p.x[e.column], p.y[e.column]);
    }
    EXPECT_NEAR((ap - p.b).norm(), 0, 1e-9) << trial;
  }
  EXPECT_GT(feasible, 300);
  EXPECT_GT(infeasible, 5);  // the capped class is sometimes empty
}

TEST(ThreeRowSimplex, WarmStartAgreesWithColdStart) {
  pullbounds::geometry::Random rng(8);
  const int n = 60;
  Problem p = random_problem(rng, n, true, false);
  ThreeRowSimplex warm;
  int warm_hits = 0;
  for (int step = 0; step < 200; ++step) {
    for (int j = 0; j < n; ++j) p.c[j] = std::sin(0.05 * step * (j + 1)) + 0.1 * p.x[j];
    ThreeRowSimplex cold;
    const auto sc = cold.solve({p.x.data(), p.y.data(), p.u.data(), n}, p.c.data(), p.b);
    const auto sw = warm.solve({p.x.data(), p.y.data(), p.u.data(), n}, p.c.data(), p.b);
    ASSERT_EQ(sc, sw);
    if (sc != ThreeRowSimplex::Status::Optimal) continue;
    warm_hits += warm.warm_started();
    EXPECT_NEAR(cold.objective(), warm.objective(), 1e-12);
  }
  EXPECT_GT(warm_hits, 150);
}

TEST(ThreeRowSimplex, CollinearPointsLeaveARedundantRow) {
  // All points on the line y = 2x: the third row is implied by the second.
  std::vector<double> x{-1, -0.5, 0, 0.5, 1}, y, u(5, kInf), c{3, 1, 0, 2, 5};
  for (double v : x) y.push_back(2 * v);
  ThreeRowSimplex lp;
  ASSERT_EQ(lp.solve({x.data(), y.data(), u.data(), 5}, c.data(), Eigen::Vector3d(1, 0.25, 0.5)),
            ThreeRowSimplex::Status::Optimal);
  // min over p with mean 0.25 on the points: mix 0 and 0.5 equally -> (0 + 2) / 2 = 1.
  EXPECT_NEAR(lp.objective(), 1.0, 1e-12);
  // Off the line: infeasible.
  EXPECT_EQ(lp.solve({x.data(), y.data(), u.data(), 5}, c.data(), Eigen::Vector3d(1, 0.25, 0.6)),
            ThreeRowSimplex::Status::Infeasible);
}

// The dual path (boxed problems) against the primal path, which the
// enumeration test above checks: random caps (some zero), ranged rows, warm
// sequences of changing costs, duplicate points, and empty classes.
TEST(ThreeRowSimplex, DualPathAgreesWithThePrimalOnBoxedProblems) {
  pullbounds::geometry::Random rng(11);
  int dual_solves = 0, optimal = 0, infeasible = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 4 + trial % 60;
    Problem p = random_problem(rng, n, true, trial % 5 == 0);
    const double fraction = rng.uniform(0.05, 1.0);
    for (int j = 0; j < n; ++j) p.u[j] = (trial % 7 == 3 && j % 9 == 0) ? 0.0 : rng.uniform(0.5, 1.5) / (fraction * n);
    const double range = trial % 3 == 0 ? 0.0 : rng.uniform(0.0, 0.2);
    if (trial % 11 == 0) p.b[1] += 0.8;  // often an empty class
    ThreeRowSimplex dual, primal;
    primal.set_method(ThreeRowSimplex::Method::Primal);
    for (int step = 0; step < 12; ++step) {
      for (int j = 0; j < n; ++j) p.c[j] = std::sin(0.3 * step * (j + 1) + trial) + 0.2 * p.y[j];
      const ThreeRowSimplex::Columns cols{p.x.data(), p.y.data(), p.u.data(), n, range, range};
      const auto sd = dual.solve(cols, p.c.data(), p.b);
      const auto sp = primal.solve(cols, p.c.data(), p.b);
      ASSERT_EQ(sd, sp) << trial << " step " << step;
      EXPECT_FALSE(primal.used_dual());
      if (sd != ThreeRowSimplex::Status::Optimal) {
        ++infeasible;
        continue;
      }
      ++optimal;
      dual_solves += dual.used_dual();
      EXPECT_NEAR(dual.objective(), primal.objective(), 1e-9) << trial << " step " << step;
      Eigen::Vector3d ap = Eigen::Vector3d::Zero();
      for (const auto& e : dual.support()) {
        EXPECT_GE(e.value, 0.0);
        EXPECT_LE(e.value, p.u[e.column] + 1e-9);
        ap += e.value * Eigen::Vector3d(1, p.x[e.column], p.y[e.column]);
      }
      EXPECT_NEAR(ap[0], p.b[0], 1e-9);
      EXPECT_LE(std::abs(ap[1] - p.b[1]), range + 1e-9);
      EXPECT_LE(std::abs(ap[2] - p.b[2]), range + 1e-9);
    }
  }
  EXPECT_GT(optimal, 1000);
  EXPECT_GT(infeasible, 20);
  EXPECT_GT(dual_solves, optimal * 9 / 10);  // the fallback is the exception
}

// The dual ratio test selects over the candidates at or below a threshold
// estimated from a sample of the columns, and over every candidate when that
// set does not hold the turn. On problems the size of the solver's real ones
// (grids of 200-2500 points, equal caps 1/(f n), moment-like costs with the
// ties a symmetric grid makes, a root search's slowly moving costs, cold
// and warm), both the partial and the complete selections must occur, and
// every optimum must equal the primal path's.
TEST(ThreeRowSimplex, PartialRatioTestsAgreeWithThePrimalOnLargeGrids) {
  pullbounds::geometry::Random rng(23);
  int ratio_tests = 0, full_ratio_tests = 0, wide_ratio_tests = 0, optimal = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int side = 14 + 3 * trial;  // 196 .. 5041 points
    const int n = side * side;
    std::vector<double> x, y, u, c(static_cast<size_t>(n));
    for (int i = 0; i < side; ++i)
      for (int k = 0; k < side; ++k) {
        x.push_back(-1.0 + 2.0 * (i + 0.5) / side);
        y.push_back(-1.0 + 2.0 * (k + 0.5) / side);
      }
    const double f = rng.uniform(0.1, 0.9);
    u.assign(static_cast<size_t>(n), 1.0 / (f * n));
    // A CoP the class can have: the f-share of the square nearest a side has
    // its centroid 1 - f from the centre, so |b1|, |b2| <= (1 - f) / 2 holds.
    const double reach = 0.5 * (1.0 - f);
    const Eigen::Vector3d b(1.0, rng.uniform(-reach, reach), trial % 3 == 0 ? 0.0 : rng.uniform(-reach, reach));
    const double range = trial % 4 == 1 ? rng.uniform(0.0, 0.05) : 0.0;
    ThreeRowSimplex dual, primal;
    primal.set_method(ThreeRowSimplex::Method::Primal);
    const double cx = rng.uniform(-3, 3);
    for (int step = 0; step < 10; ++step) {
      // A centre of rotation approaching the object, as a root search's
      // steps do: costs |p - centre| (equal on the grid's symmetric pairs).
      const double cy = 4.0 / (1.0 + step) * (trial % 2 ? 1 : -1);
      for (int j = 0; j < n; ++j) c[static_cast<size_t>(j)] = std::hypot(x[j] - cx, y[j] - cy);
      const ThreeRowSimplex::Columns cols{x.data(), y.data(), u.data(), n, range, range};
      const auto sd = dual.solve(cols, c.data(), b);
      const auto sp = primal.solve(cols, c.data(), b);
      ASSERT_EQ(sd, sp) << trial << " step " << step;
      ASSERT_EQ(sd, ThreeRowSimplex::Status::Optimal) << trial << " step " << step;
      ++optimal;
      EXPECT_TRUE(dual.used_dual()) << trial << " step " << step;
      EXPECT_NEAR(dual.objective(), primal.objective(), 1e-9 * (1.0 + std::abs(primal.objective())))
          << trial << " step " << step;
      ratio_tests += dual.ratio_tests();
      full_ratio_tests += dual.full_ratio_tests();
      wide_ratio_tests += dual.wide_ratio_tests();
    }
  }
  EXPECT_EQ(optimal, 240);
  EXPECT_GT(ratio_tests, 500);
  EXPECT_GT(wide_ratio_tests, 0);                   // the wider partial set ran, and agreed
  EXPECT_GT(full_ratio_tests, 0);                   // the fallback ran, and agreed
  EXPECT_LT(full_ratio_tests, ratio_tests / 4);     // the partial selection is the rule
}

// solution_dot and value read the same solution as support(): on both
// paths (primal for uncapped problems, dual for boxed ones), for random
// vectors v, sum over the support of p_j v_j equals solution_dot(v), every
// support entry is value(column), every other column has value 0, the
// objective is solution_dot(cost) and second_dot() solution_dot(second).
TEST(ThreeRowSimplex, SolutionDotAndValueReadTheSupport) {
  pullbounds::geometry::Random rng(21);
  int checked_dual = 0, checked_primal = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 5 + trial % 90;
    const bool capped = trial % 2 == 0;
    Problem p = random_problem(rng, n, capped, trial % 7 == 0);
    ThreeRowSimplex lp;
    for (int step = 0; step < 4; ++step) {
      for (int j = 0; j < n; ++j) p.c[j] = std::cos(0.4 * step * (j + 2) + trial) + 0.3 * p.x[j];
      std::vector<double> w(static_cast<size_t>(n));
      for (double& e : w) e = rng.uniform(-2, 2);
      // Every other solve asks for a second dot product, summed in the
      // objective's pass; it must be solution_dot's, bit for bit.
      const double* second = step % 2 == 0 ? w.data() : nullptr;
      if (lp.solve({p.x.data(), p.y.data(), p.u.data(), n}, p.c.data(), p.b, second) !=
          ThreeRowSimplex::Status::Optimal)
        continue;
      EXPECT_EQ(lp.second_dot(), second ? lp.solution_dot(w.data()) : 0.0) << trial << " " << step;
      std::vector<double> v(static_cast<size_t>(n));
      for (double& e : v) e = rng.uniform(-2, 2);
      double by_support = 0.0;
      std::vector<char> in_support(static_cast<size_t>(n), 0);
      for (const auto& e : lp.support()) {
        by_support += e.value * v[static_cast<size_t>(e.column)];
        EXPECT_EQ(lp.value(e.column), e.value);
        in_support[static_cast<size_t>(e.column)] = 1;
      }
      for (int j = 0; j < n; ++j) {
        if (!in_support[static_cast<size_t>(j)]) {
          EXPECT_EQ(lp.value(j), 0.0) << trial << " " << j;
        }
      }
      EXPECT_NEAR(lp.solution_dot(v.data()), by_support, 1e-12 * (1.0 + std::abs(by_support)));
      EXPECT_EQ(lp.objective(), lp.solution_dot(p.c.data()));
      (lp.used_dual() ? checked_dual : checked_primal) += 1;
    }
  }
  EXPECT_GT(checked_dual, 100);
  EXPECT_GT(checked_primal, 100);
}

// The dual path keeps each column's bound both as a status and as its p_j;
// the primal path (a fallback on an infeasible problem, or an uncapped one)
// and seed_basis set the statuses alone. One solver taking a sequence of
// boxed problems, some infeasible (CoP outside the caps' reach), some
// uncapped, some after a seeded basis, must end each where a fresh solver
// ends: the same status and objective. (Which bound a column with a zero
// reduced cost keeps is not checked here: either is optimal.)
TEST(ThreeRowSimplex, WarmDualSolvesAfterPrimalSolvesAgreeWithFreshOnes) {
  pullbounds::geometry::Random rng(31);
  int after_primal = 0, dual = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 30 + 9 * trial;
    Problem p = random_problem(rng, n, true, trial % 5 == 0);
    std::vector<double> open(static_cast<size_t>(n), kInf);
    ThreeRowSimplex lp;
    bool last_primal = false;
    for (int step = 0; step < 12; ++step) {
      for (int j = 0; j < n; ++j) p.c[j] = std::cos(0.3 * step * (j + 1) + trial) + 0.2 * p.y[j];
      Eigen::Vector3d b = p.b;
      const bool infeasible = step % 4 == 1;
      const bool uncapped = step % 4 == 3;
      if (infeasible) b[1] = 3.0;  // beyond every point: no distribution has it
      if (step % 6 == 5) {
        const int seed[3] = {0, n / 2, n - 1};
        lp.seed_basis(n, seed);
      }
      const ThreeRowSimplex::Columns cols{p.x.data(), p.y.data(), uncapped ? open.data() : p.u.data(), n};
      ThreeRowSimplex fresh;
      const auto sw = lp.solve(cols, p.c.data(), b);
      const auto sf = fresh.solve(cols, p.c.data(), b);
      ASSERT_EQ(sw, sf) << trial << " step " << step;
      if (infeasible) {
        EXPECT_EQ(sw, ThreeRowSimplex::Status::Infeasible) << trial << " step " << step;
      }
      if (sw == ThreeRowSimplex::Status::Optimal) {
        EXPECT_NEAR(lp.objective(), fresh.objective(), 1e-9 * (1.0 + std::abs(fresh.objective())))
            << trial << " step " << step;
      }
      if (lp.used_dual()) {
        ++dual;
        after_primal += last_primal ? 1 : 0;
      }
      last_primal = !lp.used_dual();
    }
  }
  EXPECT_GT(dual, 150);
  EXPECT_GT(after_primal, 50);  // dual solves right after a primal one
}

// A seeded basis (seed_basis) is only a start: the optimal basis of a
// subsample of the columns (what FastSolver's coarse start carries over),
// a random one, a singular one (three copies of a column) and invalid ones
// (repeated or out-of-range columns) all end at the optimum a cold solve
// finds, on both paths.
TEST(ThreeRowSimplex, ASeededBasisEndsAtTheColdOptimum) {
  pullbounds::geometry::Random rng(23);
  int seeded = 0;
  for (int trial = 0; trial < 160; ++trial) {
    const int n = 40 + trial % 200;
    const bool capped = trial % 3 != 0;
    Problem p = random_problem(rng, n, capped, false);
    for (int j = 0; j < n; ++j) p.c[j] = std::sin(0.7 * j + trial) + 0.4 * p.y[j];
    p.x[2] = p.x[1] = p.x[0];  // three copies of column 0: a singular basis
    p.y[2] = p.y[1] = p.y[0];
    const ThreeRowSimplex::Columns cols{p.x.data(), p.y.data(), p.u.data(), n};
    ThreeRowSimplex cold;
    const auto sc = cold.solve(cols, p.c.data(), p.b);
    // The subsample: every 4th column, caps scaled to the same total.
    const int stride = 4;
    Problem q;
    for (int j = 0; j < n; j += stride) {
      q.x.push_back(p.x[j]);
      q.y.push_back(p.y[j]);
      q.c.push_back(p.c[j]);
      q.u.push_back(capped ? p.u[j] * n / ((n + stride - 1) / stride) : kInf);
    }
    const int m = static_cast<int>(q.x.size());
    ThreeRowSimplex coarse;
    int coarse_basis[3] = {0, 1, 2};
    const bool have = coarse.solve({q.x.data(), q.y.data(), q.u.data(), m}, q.c.data(), p.b) ==
                          ThreeRowSimplex::Status::Optimal &&
                      coarse.basis_columns(coarse_basis);
    std::vector<std::array<int, 3>> seeds{{0, 1, 2}, {5, 5, 7}, {-1, 3, 4}, {0, 1, n}};
    seeds.push_back({static_cast<int>(rng.uniform(3, n - 1)), 3 + trial % 5, n - 1});
    if (have) seeds.push_back({coarse_basis[0] * stride, coarse_basis[1] * stride, coarse_basis[2] * stride});
    for (const auto& s : seeds) {
      ThreeRowSimplex lp;
      lp.seed_basis(n, s.data());
      const auto st = lp.solve(cols, p.c.data(), p.b);
      ASSERT_EQ(st, sc) << trial << " seed " << s[0] << " " << s[1] << " " << s[2];
      if (st != ThreeRowSimplex::Status::Optimal) continue;
      EXPECT_NEAR(lp.objective(), cold.objective(), 1e-10) << trial << " seed " << s[0] << " " << s[1] << " " << s[2];
      ++seeded;
    }
  }
  EXPECT_GT(seeded, 600);
}

// Weak duality (lp/weak_dual_bound.h): for any duals the bound is at most
// the optimum the vertex enumeration finds (capped, uncapped, degenerate
// problems), and at the LP's optimal duals it is the optimum.
TEST(WeakDualBound, NeverExceedsTheOptimumAndIsTightAtTheOptimalDuals) {
  using pullbounds::solve::weak_dual_bound;
  pullbounds::geometry::Random rng(31);
  int checked = 0, tight = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 4 + trial % 5;
    const Problem p = random_problem(rng, n, trial % 2 == 1, trial % 4 >= 2);
    const auto optimum = brute_force(p);
    if (!optimum) continue;
    ThreeRowSimplex lp;
    const ThreeRowSimplex::Columns cols{p.x.data(), p.y.data(), p.u.data(), n};
    ASSERT_EQ(lp.solve(cols, p.c.data(), p.b), ThreeRowSimplex::Status::Optimal) << trial;
    const Eigen::Vector3d star = lp.duals();
    const auto at_star = weak_dual_bound(cols, p.c.data(), p.b, star);
    EXPECT_NEAR(at_star.value, *optimum, 1e-9) << trial;
    tight += std::abs(at_star.value - *optimum) <= 1e-9;
    for (double noise : {1e-9, 1e-4, 1e-2, 0.3, 3.0}) {
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d pi =
            star + noise * Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        const auto bound = weak_dual_bound(cols, p.c.data(), p.b, pi);
        EXPECT_LE(bound.value - bound.margin, *optimum + 1e-10) << trial << " noise " << noise;
        EXPECT_TRUE(std::isfinite(bound.value));  // uncapped columns lower pi0 instead of giving -inf
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 4000);
  EXPECT_GT(tight, 200);
}

// Ranged rows (the certified cells' relaxation): against the LP (primal path,
// checked by the enumeration above without ranges, by the dual path's test
// with them), random caps and ranges.
TEST(WeakDualBound, CoversRangedRowsAndMixedCaps) {
  using pullbounds::solve::weak_dual_bound;
  pullbounds::geometry::Random rng(32);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 5 + trial % 40;
    Problem p = random_problem(rng, n, true, trial % 5 == 0);
    for (int j = 0; j < n; ++j) p.u[j] = j % 7 == 2 ? kInf : (j % 11 == 4 ? 0.0 : rng.uniform(0.5, 1.5) / (0.5 * n));
    const double range = trial % 3 == 0 ? 0.0 : rng.uniform(0.0, 0.2);
    const ThreeRowSimplex::Columns cols{p.x.data(), p.y.data(), p.u.data(), n, range, range};
    ThreeRowSimplex lp;
    lp.set_method(ThreeRowSimplex::Method::Primal);
    if (lp.solve(cols, p.c.data(), p.b) != ThreeRowSimplex::Status::Optimal) continue;
    const auto at_star = weak_dual_bound(cols, p.c.data(), p.b, lp.duals());
    EXPECT_NEAR(at_star.value, lp.objective(), 1e-9) << trial;
    for (double noise : {1e-6, 1e-2, 1.0}) {
      const Eigen::Vector3d pi =
          lp.duals() + noise * Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const auto bound = weak_dual_bound(cols, p.c.data(), p.b, pi);
      EXPECT_LE(bound.value - bound.margin, lp.objective() + 1e-10) << trial << " noise " << noise;
      // A wrong Boxed hint (an uncapped column is present) changes nothing.
      ThreeRowSimplex::Columns hinted = cols;
      hinted.caps = ThreeRowSimplex::Columns::Caps::Boxed;
      const auto rehinted = weak_dual_bound(hinted, p.c.data(), p.b, pi);
      EXPECT_EQ(rehinted.value, bound.value);
      EXPECT_EQ(rehinted.margin, bound.margin);
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
}

// The rounding margin: the computed bound lies within `margin` of the exact
// D(pi) (evaluated in binary128 from the same doubles), on badly scaled
// problems where the sum cancels (costs ~1e3 against pi0 ~1e3, thousands of
// columns), and every uncapped column's reduced cost under the returned pi0
// is >= 0 exactly, so D(pi) is a valid bound and `value > margin` proves the
// optimum positive.
TEST(WeakDualBound, TheMarginCoversTheRounding) {
  using pullbounds::solve::weak_dual_bound;
  using Quad = __float128;
  pullbounds::geometry::Random rng(33);
  int cases = 0;
  double worst_share = 0.0;  // largest |computed - exact| / margin
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 10 + (trial * 37) % 3000;
    const double scale = std::pow(10.0, rng.uniform(-3, 4));
    std::vector<double> x(n), y(n), u(n), c(n);
    const bool open = trial % 4 == 1, mixed = trial % 4 == 2;
    const Eigen::Vector3d pi(scale * rng.uniform(0.9, 1.1), rng.uniform(-2, 2), rng.uniform(-2, 2));
    for (int j = 0; j < n; ++j) {
      x[j] = rng.uniform(-1, 1);
      y[j] = rng.uniform(-1, 1);
      // Costs near pi . a_j: the reduced costs cancel to ~1e-3 of the terms.
      c[j] = pi[0] + pi[1] * x[j] + pi[2] * y[j] + scale * 1e-3 * rng.uniform(-1, 1);
      u[j] = open || (mixed && j % 5 == 0) ? kInf : (j % 13 == 0 ? 0.0 : rng.uniform(0.5, 1.5) / (0.4 * n));
    }
    const Eigen::Vector3d b(1.0, rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
    const double range = trial % 3 == 0 ? rng.uniform(0.0, 0.1) : 0.0;
    const ThreeRowSimplex::Columns cols{x.data(), y.data(), u.data(), n, range, range};
    const auto bound = weak_dual_bound(cols, c.data(), b, pi);
    const Quad pi0 = bound.pi0, pi1 = pi[1], pi2 = pi[2];
    Quad exact = pi0 * Quad(b[0]) + pi1 * Quad(b[1]) - (pi1 < 0 ? -pi1 : pi1) * Quad(range) + pi2 * Quad(b[2]) -
                 (pi2 < 0 ? -pi2 : pi2) * Quad(range);
    for (int j = 0; j < n; ++j) {
      const Quad d = Quad(c[j]) - pi0 - pi1 * Quad(x[j]) - pi2 * Quad(y[j]);
      if (u[j] == kInf)
        EXPECT_GE(static_cast<double>(d), 0.0) << trial << " column " << j;
      else if (u[j] > 0 && d < 0)
        exact += Quad(u[j]) * d;
    }
    const double error = std::abs(static_cast<double>(Quad(bound.value) - exact));
    EXPECT_LE(error, bound.margin) << trial;
    EXPECT_LT(bound.margin, 1e-9 * (scale + 4.0)) << trial;  // and not vacuous (terms ~ scale + |pi1| + |pi2|)
    if (bound.margin > 0) worst_share = std::max(worst_share, error / bound.margin);
    ++cases;
  }
  EXPECT_EQ(cases, 120);
  EXPECT_GT(worst_share, 0.0);  // the sums did round
}
