// The planner's promise (docs/theory.md §5): along any path, the true orientation under
// any pressure distribution of a class stays inside the bounds integrated
// from that class's table fits. Checked on the shipped acrylic and MIT
// tables with random paths, start intervals and distributions of the class;
// and shown to be a real check: distributions outside the class and a
// deliberately narrowed bound are caught.
#include "geometry/random.h"
#include "mechanics/moment.h"
#include "mechanics/support_set.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"
#include "simulate/pressure_distribution.h"
#include "simulate/table_contact.h"
#include "simulate/true_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace pullbounds;
using simulate::DistributionSpec;

const Table& table(const std::string& name) {
  static std::map<std::string, Table> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/" + name)).first;
  return it->second;
}

std::vector<geometry::Vec2> support_of(const ObjectEntry& o) {
  std::vector<geometry::Vec2> s;
  for (const auto& p : o.support) s.emplace_back(p.x, p.y);
  return s;
}

// A random pull: 10-30 segments up to 2 cm, heading a random walk with the
// occasional sharp turn, so rho visits both sides and large deviations.
std::vector<Segment> random_path(geometry::Random& rng) {
  std::vector<Segment> path;
  double heading = rng.uniform(-M_PI, M_PI);
  const int n = 10 + rng.index(21);
  for (int i = 0; i < n; ++i) {
    heading += rng.uniform() < 0.15 ? rng.uniform(-2.5, 2.5) : rng.uniform(-0.3, 0.3);
    path.push_back({rng.uniform(0.0, 0.02), heading});
  }
  return path;
}

struct Outcome {
  double worst_excess = -1e300;  // max over nodes of max(l - theta, theta - u), rad
  int runs = 0;
};

// Simulates `spec` drawn from class `sim_class` against the bounds `curves`.
void run(const ObjectEntry& o, size_t k, const BoundCurves& curves, const std::string& sim_class,
         const DistributionSpec& spec, geometry::Random& rng, Outcome& out) {
  const auto support = support_of(o);
  const ContactEntry& c = o.contacts[k];
  const geometry::Vec2 cp(c.contact.x, c.contact.y), cop(c.cop.x, c.cop.y);
  const auto constraints = simulate::class_constraints(sim_class, cop, support.size());
  const auto p = simulate::make_distribution(support, constraints, spec);
  const auto r = simulate::residuals(support, constraints, p);
  ASSERT_TRUE(r.within(1e-9, 1e-9)) << o.name << " " << k << " " << spec.to_string();
  const simulate::TrueMotion motion(support, p, cp, cop);
  const auto path = random_path(rng);
  const double theta0 = rng.uniform(-4.0, 4.0);
  const bool point_start = rng.uniform() < 0.5;
  const OrientationInterval start{theta0 - (point_start ? 0.0 : rng.uniform(0.0, 0.3)),
                                  theta0 + (point_start ? 0.0 : rng.uniform(0.0, 0.3))};
  const auto truth = motion.simulate({0.0, 0.0}, theta0, path, 1e-10);
  PropagationOptions po;
  po.tolerance = 1e-10;
  const auto bounds = propagate_bounds(curves, {0.0, 0.0}, start, path, po);
  ASSERT_EQ(truth.size(), bounds.nodes.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto& b = bounds.nodes[i].bounds;
    out.worst_excess = std::max(out.worst_excess, std::max(b.lower - truth[i].theta, truth[i].theta - b.upper));
  }
  ++out.runs;
}

DistributionSpec spec_for(int i, uint64_t seed) {
  DistributionSpec s;
  s.kind = i % 3 == 0 ? DistributionSpec::Kind::Uniform
                      : (i % 3 == 1 ? DistributionSpec::Kind::Random : DistributionSpec::Kind::Extreme);
  s.seed = seed;
  return s;
}

// Integration tolerance 1e-10 per step; the fits are certified on the check
// grid only, so allow a micro-radian.
constexpr double kGuaranteeSlack = 1e-6;

TEST(Guarantee, AcrylicBoundsHoldForEveryContactClassAndDistribution) {
  const Table& t = table("acrylic.h5");
  geometry::Random rng(2024);
  Outcome out;
  const ObjectEntry& o = t.objects().at(0);
  for (size_t k = 0; k < o.contacts.size(); ++k)
    for (const std::string& cls : t.class_keys())
      for (int i = 0; i < 3; ++i) {  // uniform, random, extreme
        const BoundCurves& curves = t.curves(o.name, k, cls);
        if (!curves.feasible) continue;
        run(o, k, curves, cls, spec_for(i, rng.next_bits()), rng, out);
      }
  EXPECT_EQ(out.runs, 8 * 2 * 3);
  EXPECT_LE(out.worst_excess, kGuaranteeSlack);
}

TEST(Guarantee, MitBoundsHoldForEveryObjectAndClass) {
  const Table& t = table("mit.h5");
  geometry::Random rng(77);
  Outcome out;
  for (const ObjectEntry& o : t.objects())
    for (size_t k : {size_t{0}, size_t{3}, size_t{7}})
      for (const std::string& cls : t.class_keys()) {
        const BoundCurves& curves = t.curves(o.name, k, cls);
        if (!curves.feasible) continue;
        // Peshkin bounds are checked with distributions of the object itself.
        const std::string sim = cls == "peshkin" ? "exact" : cls;
        run(o, k, curves, sim, spec_for(rng.index(3), rng.next_bits()), rng, out);
      }
  EXPECT_GE(out.runs, 90);
  EXPECT_LE(out.worst_excess, kGuaranteeSlack);
}

// The check can fail: at rho* the exact-class distribution with the largest
// moment at omega = alpha_hat_f(rho*) (an LP vertex, outside the fraction
// class) turns faster than the fraction class allows, and a pull started at
// theta = u with that deviation leaves the fraction bounds at once.
TEST(Guarantee, DistributionsOutsideTheClassAreCaught) {
  const Table& t = table("acrylic.h5");
  const ObjectEntry& o = t.objects().at(0);
  const auto support = support_of(o);
  int caught = 0;
  for (size_t k = 0; k < o.contacts.size(); ++k) {
    const ContactEntry& c = o.contacts[k];
    const geometry::Vec2 cp(c.contact.x, c.contact.y), cop(c.cop.x, c.cop.y);
    const BoundCurves& fraction = t.curves(o.name, k, "fraction_0.25");
    const double rho_star = 1.0, omega_f = fraction.upper.value(rho_star);
    const auto frame = mechanics::contact_frame(cp, cop, rho_star);
    std::vector<double> cost;
    for (const auto& x : support) {
      const geometry::Vec2 q = frame.to_frame(x);
      cost.push_back(-mechanics::moment(q.x(), q.y(), omega_f).g);
    }
    const auto exact = simulate::class_constraints("exact", cop, support.size());
    const auto p = simulate::extreme_distribution(support, exact, cost);
    ASSERT_TRUE(simulate::residuals(support, exact, p).within(1e-9, 1e-9));
    const auto fc = simulate::class_constraints("fraction_0.25", cop, support.size());
    EXPECT_GT(simulate::residuals(support, fc, p).over_cap, 0.0);  // outside the class
    const simulate::TrueMotion motion(support, p, cp, cop);
    const double phi = 0.4, theta0 = rho_star + phi - M_PI;  // rho = theta - phi + pi
    const std::vector<Segment> path(4, Segment{0.005, phi});
    const auto truth = motion.simulate({0, 0}, theta0, path);
    const auto bounds = propagate_bounds(fraction, {0, 0}, {theta0, theta0}, path);
    double excess = 0;
    for (size_t i = 0; i < truth.size(); ++i) excess = std::max(excess, truth[i].theta - bounds.nodes[i].bounds.upper);
    if (excess > 1e-3) ++caught;
  }
  EXPECT_EQ(caught, static_cast<int>(o.contacts.size()));
}

// The check can fail: an upper bound narrowed to the lower one is crossed.
TEST(Guarantee, ANarrowedBoundIsCaught) {
  const Table& t = table("acrylic.h5");
  geometry::Random rng(6);
  Outcome out;
  const ObjectEntry& o = t.objects().at(0);
  for (size_t k = 0; k < o.contacts.size(); ++k) {
    BoundCurves narrowed = t.curves(o.name, k, "fraction_0.25");
    narrowed.upper = narrowed.lower;
    run(o, k, narrowed, "fraction_0.25", DistributionSpec::parse("uniform"), rng, out);
  }
  EXPECT_GT(out.worst_excess, 1e-3);
}

TEST(Distributions, SatisfyTheirClassAndDiffer) {
  const Table& t = table("mit.h5");
  for (const ObjectEntry& o : t.objects()) {
    const auto support = support_of(o);
    for (size_t k = 0; k < o.contacts.size(); k += 2)
      for (const std::string& cls : {std::string("exact"), std::string("fraction_0.5")}) {
        if (!t.curves(o.name, k, cls).feasible) {
          // An empty class has no distribution to give.
          const auto c = simulate::class_constraints(cls, {o.contacts[k].cop.x, o.contacts[k].cop.y}, support.size());
          EXPECT_THROW(simulate::make_distribution(support, c, DistributionSpec::parse("extreme:1")),
                       pullbounds::EmptyClassError);
          continue;
        }
        const auto c = simulate::class_constraints(cls, {o.contacts[k].cop.x, o.contacts[k].cop.y}, support.size());
        std::vector<simulate::PressureDistribution> ds;
        for (const char* s : {"uniform", "random:1", "random:2", "extreme:1", "extreme:2"}) {
          ds.push_back(simulate::make_distribution(support, c, DistributionSpec::parse(s)));
          const auto r = simulate::residuals(support, c, ds.back());
          EXPECT_TRUE(r.within(1e-9, 1e-9)) << o.name << " " << k << " " << cls << " " << s << ": sum " << r.sum
                                            << " cop " << r.cop << " neg " << r.negative << " cap " << r.over_cap;
        }
        EXPECT_NE(ds[1].p, ds[2].p);
        EXPECT_NE(ds[3].p, ds[4].p);
      }
  }
}

TEST(Distributions, UniformIsExactlyUniformWhenTheCopIsTheCentroid) {
  std::vector<geometry::Vec2> pts;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) pts.emplace_back(0.01 * i, 0.01 * j);
  const auto c = simulate::class_constraints("fraction_0.5", {0.02, 0.015}, pts.size());
  const auto d = simulate::make_distribution(pts, c, DistributionSpec::parse("uniform"));
  for (double p : d.p) EXPECT_NEAR(p, 1.0 / 20, 1e-15);
}

TEST(Distributions, SpecParsing) {
  EXPECT_EQ(DistributionSpec::parse("random:42").to_string(), "random:42");
  EXPECT_EQ(DistributionSpec::parse("extreme:0").kind, DistributionSpec::Kind::Extreme);
  EXPECT_THROW(DistributionSpec::parse("gaussian"), std::invalid_argument);
  EXPECT_THROW(DistributionSpec::parse("random:-3"), std::invalid_argument);
  EXPECT_THROW(DistributionSpec::parse("random:"), std::invalid_argument);
}

// omega of a known distribution against an independent bisection on the
// moment written out from docs/theory.md §3, for rho on both sides.
TEST(TrueMotion, OmegaIsTheRootOfTheMoment) {
  std::vector<geometry::Vec2> pts{{0.03, 0.01}, {-0.02, 0.04}, {0.01, -0.03}, {0.05, 0.05}};
  simulate::PressureDistribution p{{0.4, 0.3, 0.2, 0.1}};
  geometry::Vec2 cop = geometry::Vec2::Zero();
  for (size_t i = 0; i < pts.size(); ++i) cop += p.p[i] * pts[i];
  const geometry::Vec2 contact(-0.04, -0.02);
  const simulate::TrueMotion m(pts, p, contact, cop);
  for (double rho = -3.0; rho < 3.1; rho += 0.25) {
    // Independent: frame by explicit angles, moment -(x1 + w |x|^2)/|v|.
    const geometry::Vec2 r = cop - contact;
    const double turn = -M_PI / 2 + rho - std::atan2(r.y(), r.x());
    auto M = [&](double w) {
      double s = 0;
      for (size_t i = 0; i < pts.size(); ++i) {
        const geometry::Vec2 q = pts[i] - contact;
        const double x1 = std::cos(turn) * q.x() - std::sin(turn) * q.y();
        const double x2 = std::sin(turn) * q.x() + std::cos(turn) * q.y();
        const double v = std::hypot(-w * x2, 1 + w * x1);
        s += p.p[i] * (-(x1 + w * (x1 * x1 + x2 * x2)) / v);
      }
      return s;
    };
    double lo = -200, hi = 200;
    for (int it = 0; it < 200; ++it) (M(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    EXPECT_NEAR(m.omega(rho), 0.5 * (lo + hi), 1e-9) << rho;
  }
}

// The same on a real support set (the acrylic plate's, 8 contacts) with the
// distributions the experiments use (random, extreme, uniform) at random rho:
// hundreds of points, many near the rotation centre, where M_p is steep on
// one side and flat on the other. The oracle is plain bisection to 1e-13 on
// the perpendicular-bisector bracket, in long double. Includes the case that
// found a root finder returning its bracket's midpoint after a one-sided
// Newton run (contact 1, extreme:15, rho = -2.0008395: 16.66 for 16.254).
TEST(TrueMotion, OmegaIsTheRootOnARealSupportAtRandomRho) {
  const Table t = Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  const ObjectEntry& obj = t.objects().front();
  geometry::Random rng(2027);
  int checked = 0;
  for (size_t k = 0; k < obj.contacts.size(); ++k) {
    const simulate::TableContact sim(obj, k, "fraction_0.25");
    const std::vector<geometry::Vec2>& support = sim.support;
    const geometry::Vec2 &cp = sim.contact, &cop = sim.cop;
    for (const std::string& spec : {"random:" + std::to_string(k), std::string("extreme:15"), std::string("uniform")}) {
      const auto p = sim.distribution(DistributionSpec::parse(spec));
      const simulate::TrueMotion m(support, p, cp, cop);
      const geometry::Vec2 r = cop - cp;
      const long double d2 = static_cast<long double>(r.x()) * r.x() + static_cast<long double>(r.y()) * r.y();
      // Contact 1 with extreme:15 also samples densely around the case above.
      const bool dense = k == 1 && spec == "extreme:15";
      for (int i = 0; i < (dense ? 240 : 40); ++i) {
        const double rho = !dense || i >= 200 ? rng.uniform(-3.1, 3.1) : i == 0 ? -2.0008395 : rng.uniform(-2.0011, -2.0007);
        const long double turn = -M_PI / 2 + static_cast<long double>(rho) - std::atan2(static_cast<long double>(r.y()), r.x());
        const long double ct = std::cos(turn), st = std::sin(turn);
        auto M = [&](long double w) {
          long double s = 0;
          for (size_t j = 0; j < support.size(); ++j) {
            if (!(p.p[j] > 0)) continue;
            const long double qx = static_cast<long double>(support[j].x()) - cp.x(), qy = static_cast<long double>(support[j].y()) - cp.y();
            const long double x1 = ct * qx - st * qy, x2 = st * qx + ct * qy;
            const long double v = std::hypot(-w * x2, 1 + w * x1);
            if (v > 0) s += p.p[j] * (-(x1 + w * (x1 * x1 + x2 * x2)) / v);
          }
          return s;
        };
        const long double edge = -2.0L * std::sqrt(d2) * std::sin(static_cast<long double>(rho)) / d2;
        long double lo = std::min(edge, 0.0L) - 1e-9L, hi = std::max(edge, 0.0L) + 1e-9L;
        for (int it = 0; it < 200 && hi - lo > 1e-13L; ++it) (M(0.5L * (lo + hi)) > 0 ? lo : hi) = 0.5L * (lo + hi);
        const double w = m.omega(rho);
        ASSERT_NEAR(w, static_cast<double>(0.5L * (lo + hi)), 1e-9 * (1 + std::abs(w)))
            << "contact " << k << " " << spec << " rho " << rho;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 8 * 3 * 40 + 200);
}

}  // namespace
