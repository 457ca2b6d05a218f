// The domination proof (pullbounds/cell_domination.h): it must never accept
// a fit that dips below a cell anywhere (soundness, tried against dense
// sampling over random series and certificates), must prove the tight cases
// the fits rely on (equality at a cell end, the kink at rho = 0), and must
// point at the cell that fails.
#include "pullbounds/cell_domination.h"
#include "support/cell_sets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using pullbounds::BoundSide;
using pullbounds::testing::cells_of;
using pullbounds::DominationOptions;
using pullbounds::FourierSeries;

namespace {
std::vector<double> uniform_grid(int nodes) {
  std::vector<double> rho;
  for (int i = 0; i < nodes; ++i) rho.push_back(-M_PI + 2.0 * M_PI * i / (nodes - 1));
  rho.back() = M_PI;
  return rho;
}

FourierSeries sine_series(double amplitude) {
  FourierSeries f;
  f.a = {0.0, 0.0};
  f.b = {0.0, amplitude};
  return f;
}
}  // namespace

TEST(CellDomination, ProvesEqualityAtCellEndsAndRefusesALift) {
  // f = sin(rho); on each cell the certificate is the exact minimum of sin,
  // so f - cert = 0 at one end of most cells: the proof needs the slope there.
  const std::vector<double> rho = uniform_grid(65);
  std::vector<double> cert;
  std::vector<int32_t> status(rho.size() - 1, 0);
  for (size_t c = 0; c + 1 < rho.size(); ++c) {
    double m = std::min(std::sin(rho[c]), std::sin(rho[c + 1]));
    if (rho[c] < -M_PI / 2 && rho[c + 1] > -M_PI / 2) m = -1.0;
    cert.push_back(m);
    cert.push_back(0.0);
  }
  DominationOptions o;
  o.slack = 1e-12;
  EXPECT_TRUE(pullbounds::check_domination(sine_series(1.0), BoundSide::Upper, cells_of(rho, cert, status), o).ok);
  // Raise one cell's certificate by 1e-6: refused, and located.
  cert[2 * 20] += 1e-6;
  const auto rep = pullbounds::check_domination(sine_series(1.0), BoundSide::Upper, cells_of(rho, cert, status), o);
  ASSERT_FALSE(rep.ok);
  ASSERT_FALSE(rep.failures.empty());
  EXPECT_GE(rep.failures[0].rho_lo, rho[20] - 1e-15);
  EXPECT_LE(rep.failures[0].rho_hi, rho[21] + 1e-15);
  // The lower side mirrors it: f = sin dominates (from below) the cell maxima.
  for (size_t c = 0; c + 1 < rho.size(); ++c) {
    double m = std::max(std::sin(rho[c]), std::sin(rho[c + 1]));
    if (rho[c] < M_PI / 2 && rho[c + 1] > M_PI / 2) m = 1.0;
    cert[2 * c] = m;
  }
  EXPECT_TRUE(pullbounds::check_domination(sine_series(1.0), BoundSide::Lower, cells_of(rho, cert, status), o).ok);
}

TEST(CellDomination, ProvesTheSlopeAtTheKinkAndRefusesTooShallowASlope) {
  // f = -2 s |sin(rho/2)| ~ -s |rho| near 0; sine cells next to 0 with
  // certificate k sin(rho): dominated from above iff k <= -s on the right.
  const double s = 7.0;
  FourierSeries f;
  f.a = {0.0};
  f.b = {0.0};
  f.kink_zero = -2.0 * s;
  const std::vector<double> rho{0.0, 1e-3, 1e-2};
  std::vector<int32_t> status{0, 0};
  DominationOptions o;
  o.slack = 1e-13;
  std::vector<double> good{0.0, -1.01 * s, 0.0, -1.01 * s};
  EXPECT_TRUE(pullbounds::check_domination(f, BoundSide::Upper, cells_of(rho, good, status), o).ok);
  std::vector<double> bad{0.0, -0.99 * s, 0.0, -1.01 * s};
  EXPECT_FALSE(pullbounds::check_domination(f, BoundSide::Upper, cells_of(rho, bad, status), o).ok);
}

TEST(CellDomination, NeverAcceptsAFitThatDipsBelowACellOverRandomCases) {
  std::mt19937_64 rng(1214);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  const std::vector<double> rho = uniform_grid(41);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    FourierSeries f;
    const int K = 1 + static_cast<int>(unit(rng) * 8);
    f.a.assign(K + 1, 0.0);
    f.b.assign(K + 1, 0.0);
    for (int k = 0; k <= K; ++k) {
      f.a[k] = u(rng) / (1 + k * k);
      if (k > 0) f.b[k] = u(rng) / (1 + k * k);
    }
    f.kink_zero = u(rng);
    f.kink_pi = u(rng);
    // Certificates: a dense-sampled minimum of f on each cell lowered by a
    // random margin (1e-4 .. 2e-3 rad/m), with a random sine term; in half
    // the trials one random cell is then raised by up to 2e-3 (often unsafe
    // by a little, somewhere inside the cell).
    std::vector<double> cert;
    const bool spoil = trial % 2 == 1;
    const size_t spoiled = static_cast<size_t>(unit(rng) * (rho.size() - 1)) % (rho.size() - 1);
    std::vector<int32_t> status(rho.size() - 1, 0);
    for (size_t c = 0; c + 1 < rho.size(); ++c) {
      const double k1 = 0.2 * u(rng);
      double m = 1e300;
      for (int q = 0; q <= 200; ++q) {
        const double r = rho[c] + (rho[c + 1] - rho[c]) * q / 200.0;
        m = std::min(m, f.value(r) - k1 * std::sin(r));
      }
      cert.push_back(m - 1e-4 - 2e-3 * unit(rng) + (spoil && c == spoiled ? 4e-3 * unit(rng) : 0.0));
      cert.push_back(k1);
    }
    DominationOptions o;
    o.slack = 1e-12;
    const auto rep = pullbounds::check_domination(f, BoundSide::Upper, cells_of(rho, cert, status), o);
    // Dense truth: the smallest f - cert over 2000 points per cell.
    double worst = 1e300;
    for (size_t c = 0; c + 1 < rho.size(); ++c)
      for (int q = 0; q <= 2000; ++q) {
        const double r = rho[c] + (rho[c + 1] - rho[c]) * q / 2000.0;
        worst = std::min(worst, f.value(r) - cert[2 * c] - cert[2 * c + 1] * std::sin(r));
      }
    if (rep.ok) {
      ++accepted;
      EXPECT_GE(worst, -1e-12) << "trial " << trial << ": accepted, yet f dips below a cell by " << -worst;
      EXPECT_LE(rep.min_margin, worst + 1e-12) << "the proven margin must not exceed the true one";
    } else {
      ++refused;
    }
    if (worst < -1e-9) {
      EXPECT_FALSE(rep.ok) << "trial " << trial;
    }
  }
  EXPECT_GT(accepted, 30);  // the random margins make both outcomes common
  EXPECT_GT(refused, 30);
}

TEST(CellDomination, CurvatureBoundIsTheCoefficientSum) {
  FourierSeries f;
  f.a = {5.0, 1.0, -2.0};
  f.b = {0.0, 0.5, 0.25};
  f.kink_zero = 4.0;
  f.kink_pi = -8.0;
  // sum k^2 (|a_k| + |b_k|) + (|z| + |p|) / 4 = 1.5 + 4 * 2.25 + 3 = 13.5
  EXPECT_DOUBLE_EQ(pullbounds::series_curvature_bound(f), 13.5);
  // and it bounds |f''| away from the kinks (finite differences)
  for (double r = 0.1; r < 3.0; r += 0.1) {
    const double h = 1e-4;
    const double d2 = (f.value(r + h) - 2 * f.value(r) + f.value(r - h)) / (h * h);
    EXPECT_LE(std::abs(d2), 13.5 + 1e-3);
  }
}
