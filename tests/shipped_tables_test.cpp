// The shipped tables keep their promise off every grid (the certified-tables acceptance
// test): at held-out rho the fits, the certified curves (min of fit and cell
// envelope, cell_envelope.h) and the piecewise-linear bound the propagation
// integrates (linear_bound.h) are never on the unsafe side of a direct solve (fast solver, same discretisation as the table, rebuilt from the
// config the table records). The rho are ours, not the sweep's: uniform
// random, log-spaced toward 0 and pi from both sides, and clusters around the
// steepest steps of each sampled curve.
#include "config/config.h"
#include "model/object_model.h"
#include "pullbounds/cell_envelope.h"
#include "pullbounds/linear_bound.h"
#include "pullbounds/table.h"
#include "solve/fast_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {
using namespace pullbounds;

constexpr double kUnsafeTolerance = 1e-9;  // rad/m: the acceptance threshold

std::vector<double> held_out_rho(const BoundCurves& c, const std::vector<double>& rho_samples, std::mt19937_64& rng,
                                 int uniform) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<double> r;
  for (int i = 0; i < uniform; ++i) r.push_back(u(rng));
  for (double e = 1e-7; e < 0.3; e *= 2.2)
    for (double z : {0.0, M_PI, -M_PI})
      for (double s : {-1.0, 1.0}) {
        const double x = z + s * e;
        if (x >= -M_PI && x <= M_PI) r.push_back(x);
      }
  // The steepest sampled steps of both bounds, with a cluster of rho across each.
  std::vector<std::pair<double, size_t>> steep;
  for (size_t i = 0; i + 1 < rho_samples.size(); ++i)
    steep.push_back({std::max(std::abs(c.omega_hi[i + 1] - c.omega_hi[i]), std::abs(c.omega_lo[i + 1] - c.omega_lo[i])), i});
  std::sort(steep.rbegin(), steep.rend());
  for (size_t k = 0; k < std::min<size_t>(3, steep.size()); ++k) {
    const size_t i = steep[k].second;
    std::uniform_real_distribution<double> in(rho_samples[i], rho_samples[i + 1]);
    for (int j = 0; j < 8; ++j) r.push_back(in(rng));
  }
  return r;
}

void check_table(const std::string& name, int contacts_per_object, int uniform) {
  const Table t = Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/" + name);
  const config::Config cfg = config::parse_config(t.config_text(), std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/" +
                                                                       t.config_name() + ".yaml");
  const auto models = model::build_models(cfg);
  std::mt19937_64 rng(4711);
  long checked = 0;
  double worst = -1e300, worst_certified = -1e300, width_fit = 0.0, width_certified = 0.0;
  for (size_t o = 0; o < cfg.objects.size(); ++o) {
    const auto& spec = cfg.objects[o];
    const ObjectEntry& entry = t.object(spec.name);
    ASSERT_EQ(entry.contacts.size(), spec.contacts.size());
    std::vector<size_t> picks(spec.contacts.size());
    for (size_t k = 0; k < picks.size(); ++k) picks[k] = k;
    std::shuffle(picks.begin(), picks.end(), rng);
    picks.resize(std::min<size_t>(picks.size(), static_cast<size_t>(contacts_per_object)));
    for (size_t k : picks) {
      for (size_t c = 0; c < cfg.classes.size(); ++c) {
        const BoundCurves& curves = entry.contacts[k].classes[c];
        if (!curves.feasible) continue;
        const auto set = models[o].support_set(k, cfg.classes[c]);
        solve::FastSolver fast(solve::FastOptions{1e-12});
        const CertifiedCurve cu(curves, CertifiedCurve::Side::Upper), cl(curves, CertifiedCurve::Side::Lower);
        const LinearBound pu(curves, LinearBound::Side::Upper), pl(curves, LinearBound::Side::Lower);
        EXPECT_TRUE(cu.uses_cells() && cl.uses_cells()) << spec.name << " contact " << k;
        for (double r : held_out_rho(curves, entry.contacts[k].rho, rng, uniform)) {
          const solve::BoundResult b = fast.solve(set, r);
          ASSERT_EQ(b.status, solve::BoundStatus::Ok) << spec.name << " contact " << k << " rho " << r;
          const double unsafe = std::max(b.omega_hi - curves.upper.value(r), curves.lower.value(r) - b.omega_lo);
          worst = std::max(worst, unsafe);
          ++checked;
          EXPECT_LE(unsafe, kUnsafeTolerance) << name << " " << spec.name << " contact " << k << " "
                                              << curves.class_key << " rho " << r << ": solve [" << b.omega_lo << ", "
                                              << b.omega_hi << "], fits [" << curves.lower.value(r) << ", "
                                              << curves.upper.value(r) << "]";
          const double hi = cu.value(r), lo = cl.value(r);
          const double unsafe_certified = std::max(b.omega_hi - hi, lo - b.omega_lo);
          worst_certified = std::max(worst_certified, unsafe_certified);
          width_fit += curves.upper.value(r) - curves.lower.value(r);
          width_certified += hi - lo;
          EXPECT_LE(unsafe_certified, kUnsafeTolerance)
              << name << " " << spec.name << " contact " << k << " " << curves.class_key << " rho " << r
              << ": solve [" << b.omega_lo << ", " << b.omega_hi << "], certified [" << lo << ", " << hi << "]";
          // What the propagation integrates (linear_bound.h) as well.
          EXPECT_LE(std::max(b.omega_hi - pu.value(r), pl.value(r) - b.omega_lo), kUnsafeTolerance)
              << name << " " << spec.name << " contact " << k << " " << curves.class_key << " rho " << r
              << ": solve [" << b.omega_lo << ", " << b.omega_hi << "], linear [" << pl.value(r) << ", "
              << pu.value(r) << "]";
          // Never looser than the fits (up to the tabulation's shift, ~1e-8).
          EXPECT_LE(hi, curves.upper.value(r) + 1e-6);
          EXPECT_GE(lo, curves.lower.value(r) - 1e-6);
        }
      }
    }
  }
  EXPECT_GT(checked, 500);
  std::printf("%s: %ld held-out rho checked, worst unsafe excursion %.3g rad/m (fits), %.3g rad/m (certified "
              "curves); summed width certified / fits %.4f\n",
              name.c_str(), checked, worst, worst_certified, width_certified / width_fit);
}
}  // namespace

TEST(ShippedTables, AcrylicFitsAreSafeAtHeldOutRho) { check_table("acrylic.h5", 8, 150); }
TEST(ShippedTables, MitFitsAreSafeAtHeldOutRho) { check_table("mit.h5", 2, 40); }
