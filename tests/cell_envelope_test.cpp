// The continuous envelope of certified cells and the certified curve (pullbounds/cell_envelope.h).
#include "support/cell_sets.h"
#include "pullbounds/cell_envelope.h"
#include "pullbounds/linear_bound.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"
#include "pullbounds/pull_step.h"

#include "support/curve_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

namespace {

using namespace pullbounds::testing::curve_fixtures;

// A ragged random cell set over [-pi, pi]: random widths, staircase jumps of
// both signs at the nodes, sine cells (k0 = 0) at the zeros of sin, tiny and
// huge magnitudes (scale).
RandomCells random_cells(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomCells c;
  std::vector<double> w(n);
  double total = 0.0;
  for (double& x : w) total += (x = 0.05 + u(rng));
  c.rho.push_back(-M_PI);
  for (int i = 0; i + 1 < n; ++i) c.rho.push_back(c.rho.back() + 2.0 * M_PI * w[i] / total);
  c.rho.push_back(M_PI);
  for (int i = 0; i < n; ++i) {
    const bool zero_end = std::abs(std::sin(c.rho[i])) < 1e-12 || std::abs(std::sin(c.rho[i + 1])) < 1e-12;
    const double k1 = scale * (u(rng) - 0.5) * 40.0;
    const double k0 = zero_end ? 0.0 : scale * (u(rng) - 0.5) * 20.0;
    const double gap = scale * u(rng) * 5.0;
    c.upper.insert(c.upper.end(), {k0 + gap, k1});
    c.lower.insert(c.lower.end(), {k0 - gap, k1});
    c.status.push_back(pullbounds::BoundStatus::Ok);
    c.kind.push_back(pullbounds::CellKind::Affine);
  }
  return c;
}

double cert_at(const std::vector<double>& cert, size_t cell, double r) { return cert[2 * cell] + cert[2 * cell + 1] * std::sin(r); }

TEST(CellEnvelope, HoldsOnEveryCellIsContinuousAndWraps) {
  // E >= every cell's certificate on its whole cell (upper; <= for lower):
  // probed at the cell ends, one ulp inside and outside them, and at random
  // interior rho; continuous at every node (the one-ulp neighbours agree to
  // the slope times a few ulps); 2 pi periodic. Over 60 random sets at
  // scales 1e-3 .. 1e3.
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long probes = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double scale = std::pow(10.0, -3.0 + 6.0 * (trial % 7) / 6.0);
    const RandomCells c = random_cells(rng, 3 + trial * 7, scale);
    for (const auto side : {CellEnvelope::Side::Upper, CellEnvelope::Side::Lower}) {
      const bool upper = side == CellEnvelope::Side::Upper;
      const std::vector<double>& cert = upper ? c.upper : c.lower;
      const CellEnvelope e(c, side);
      ASSERT_FALSE(e.empty());
      const double sigma = upper ? 1.0 : -1.0;
      for (size_t k = 0; k + 1 < c.rho.size(); ++k) {
        std::vector<double> at{c.rho[k], c.rho[k + 1], std::nextafter(c.rho[k], 10.0), std::nextafter(c.rho[k + 1], -10.0)};
        for (int j = 0; j < 8; ++j) at.push_back(c.rho[k] + u(rng) * (c.rho[k + 1] - c.rho[k]));
        for (double r : at) {
          ++probes;
          ASSERT_GE(sigma * (e.value(r) - cert_at(cert, k, r)), 0.0)
              << "trial " << trial << " cell " << k << " rho " << r << " envelope " << e.value(r);
        }
        // Continuity at the right node (and across the wrap at pi).
        const double r = c.rho[k + 1];
        const double left = e.value(std::nextafter(r, -10.0));
        const double right = k + 2 < c.rho.size() ? e.value(std::nextafter(r, 10.0)) : e.value(-M_PI);
        EXPECT_NEAR(left, right, 1e-11 * scale + e.max_slope() * 1e-14) << "trial " << trial << " node " << k + 1;
      }
      for (int j = 0; j < 20; ++j) {
        const double r = -M_PI + 2.0 * M_PI * u(rng);
        EXPECT_NEAR(e.value(r + 2.0 * M_PI * 3), e.value(r), 1e-11 * scale + e.max_slope() * 1e-13);
        EXPECT_NEAR(e.value(r - 2.0 * M_PI), e.value(r), 1e-11 * scale + e.max_slope() * 1e-13);
      }
    }
  }
  EXPECT_GT(probes, 100000);
}

TEST(CellEnvelope, IsTheCellsThemselvesWhereTheyChain) {
  // Cells that agree at every node (a continuous staircase: here one sine
  // curve cut into cells) need no ramp: the envelope is the curve itself up
  // to its round-off allowance.
  std::vector<double> rho, cert;
  std::vector<int32_t> status;
  for (int i = 0; i <= 64; ++i) rho.push_back(-M_PI + 2.0 * M_PI * i / 64);
  rho.back() = M_PI;
  for (int i = 0; i < 64; ++i) {
    cert.insert(cert.end(), {0.0, -7.5});
    status.push_back(0);
  }
  const CellEnvelope e(pullbounds::testing::cells_of(rho, cert, status), CellEnvelope::Side::Upper);
  for (double r = -3.1; r < 3.1; r += 0.0137) {
    EXPECT_GE(e.value(r), -7.5 * std::sin(r));
    EXPECT_LE(e.value(r), -7.5 * std::sin(r) + 1e-10);
  }
}

TEST(CellEnvelope, RefusesMalformedCellsAndIsEmptyWithAnUncertifiedCell) {
  using pullbounds::testing::cells_of;
  const auto up = CellEnvelope::Side::Upper;
  std::vector<double> rho{-M_PI, 0.0, M_PI}, cert{0.0, 1.0, 0.0, 1.0};
  std::vector<int32_t> status{0, 0};
  EXPECT_NO_THROW(CellEnvelope(cells_of(rho, cert, status), up));
  EXPECT_THROW(CellEnvelope(cells_of({-M_PI}, {}, {}), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of(rho, {0.0, 1.0}, status), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of(rho, cert, {0}), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of({-M_PI, 1.0, 0.5}, cert, status), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of({-M_PI, 0.0, 3.0}, cert, status), up), std::invalid_argument);
  EXPECT_THROW(CellEnvelope(cells_of(rho, {0.0, NAN, 0.0, 1.0}, status), up), std::invalid_argument);
  EXPECT_TRUE(CellEnvelope(cells_of(rho, cert, {0, 1}), up).empty());
}

TEST(CertifiedCurve, IsTheTighterOfFitAndCellsAndCoversTheOuterCellsToo) {
  // Upper fit 10 rad/m, inner cells 1, outer cells 2 (constant): the curve is
  // min(fit, cells) = 1 for a table dominating its inner cells, and
  // min(fit, max(inner, outer)) = 2 for one dominating the outer cells; an
  // uncertified outer cell leaves the fit alone (the inner cells do not bound
  // the continuous object). Lower mirrored with -10 / -1 / -2.
  BoundCurves c = curves(FourierSeries{{10.0}, {0.0}}, FourierSeries{{-10.0}, {0.0}});
  using pullbounds::testing::cells_of;
  c.cells = cells_of({-M_PI, 0.0, M_PI}, {1.0, 0.0, 1.0, 0.0}, {0, 0});
  c.cells.lower = {-1.0, 0.0, -1.0, 0.0};
  c.outer_cells = cells_of({-M_PI, -1.0, 1.0, M_PI}, {2.0, 0.0, 2.0, 0.0, 2.0, 0.0}, {0, 0, 0});
  c.outer_cells.lower = {-2.0, 0.0, -2.0, 0.0, -2.0, 0.0};
  auto check = [&](const BoundCurves& b, double expect) {
    const CertifiedCurve up(b, CertifiedCurve::Side::Upper), lo(b, CertifiedCurve::Side::Lower);
    for (double r : {-3.0, -1.0, 0.0, 0.5, 2.9, 7.0}) {
      EXPECT_NEAR(up.value(r), expect, 1e-9) << to_string(b.dominates) << " rho " << r;
      EXPECT_GE(up.value(r), expect);
      EXPECT_NEAR(lo.value(r), -expect, 1e-9) << to_string(b.dominates) << " rho " << r;
      EXPECT_LE(lo.value(r), -expect);
    }
  };
  check(c, 1.0);
  c.dominates = pullbounds::Dominates::Outer;
  check(c, 2.0);
  c.outer_cells.status[1] = pullbounds::BoundStatus::InfeasibleClass;
  check(c, 10.0);
  c.feasible = false;
  EXPECT_THROW(CertifiedCurve(c, CertifiedCurve::Side::Upper), pullbounds::EmptyClassError);
}

}  // namespace
