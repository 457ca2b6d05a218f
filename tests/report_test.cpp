// Distance to convergence (experiments/convergence_distance.h) against closed
// forms, and the Table I report on the smoke config: the contract columns and
// the ordering the class nesting implies.
#include "experiments/convergence_distance.h"
#include "experiments/discretization_error.h"
#include "support/run_command.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using pullbounds::experiments::ConvergenceStatus;
using pullbounds::experiments::distance_to_converge;
using pullbounds::experiments::distance_to_converge_flow;
using pullbounds::experiments::linear_interpolant;

const double kStart = M_PI / 2, kStop = M_PI / 180;

// rho' = -k sin rho: tan(rho/2) = tan(rho0/2) exp(-k s), so
// s = ln(tan(rho0/2) / tan(rho1/2)) / k.
TEST(ConvergenceDistance, MatchesTheClosedFormForASineBound) {
  for (double k : {3.0, 11.0, 40.0}) {
    const auto d = distance_to_converge([k](double r) { return -k * std::sin(r); });
    ASSERT_TRUE(d.usable()) << d.message;
    EXPECT_NEAR(d.distance, std::log(std::tan(kStart / 2) / std::tan(kStop / 2)) / k, 1e-9) << k;
  }
}

// Given the flow instead of the rate: the same closed form from the exact
// flow tan(rho/2) = tan(rho0/2) exp(-k s), and a flow that never reaches
// the stopping angle (it stalls at 0.5 rad) is reported as such.
TEST(ConvergenceDistance, FlowGivesTheClosedFormToo) {
  for (double k : {3.0, 11.0, 40.0}) {
    const auto d = distance_to_converge_flow(
        [k](double r, double s) { return 2.0 * std::atan(std::tan(0.5 * r) * std::exp(-k * s)); });
    ASSERT_TRUE(d.usable()) << d.message;
    EXPECT_NEAR(d.distance, std::log(std::tan(kStart / 2) / std::tan(kStop / 2)) / k, 1e-9) << k;
  }
  const auto stall = distance_to_converge_flow([](double r, double s) { return 0.5 + (r - 0.5) * std::exp(-s); });
  EXPECT_FALSE(stall.usable());
}

// A piecewise-linear gamma (the sampled curves' interpolant) has the exact
// distance sum over pieces of int drho / -(a + b rho) = ln(g(r0) / g(r1)) / -b.
TEST(ConvergenceDistance, MatchesTheExactIntegralOfAPiecewiseLinearBound) {
  std::vector<double> rho, g;
  for (int i = 0; i <= 40; ++i) {
    rho.push_back(-M_PI + 2 * M_PI * i / 40);
    g.push_back(-(8 + 3 * std::cos(3 * rho.back())) * std::sin(rho.back()) - 0.3 * std::sin(2 * rho.back()));
  }
  const auto f = linear_interpolant(rho, g);
  double exact = 0;
  // Integrate ds = drho / -f(rho) from kStop to kStart piece by piece.
  std::vector<double> cuts{kStop};
  for (double r : rho)
    if (r > kStop && r < kStart) cuts.push_back(r);
  cuts.push_back(kStart);
  for (size_t i = 1; i < cuts.size(); ++i) {
    const double a = cuts[i - 1], b = cuts[i], fa = f(a), fb = f(b);
    const double slope = (fb - fa) / (b - a);
    exact += std::abs(slope) < 1e-14 ? (b - a) / -fa : -std::log(fb / fa) / slope;
  }
  const auto d = distance_to_converge(f);
  ASSERT_TRUE(d.usable()) << d.message;
  EXPECT_NEAR(d.distance, exact, 1e-8 * exact);
}

TEST(ConvergenceDistance, ABoundThatNeverReturnsDoesNotConverge) {
  // gamma = 0.5 - sin(rho) vanishes at 30 degrees: rho stalls there.
  const auto d = distance_to_converge([](double r) { return 0.5 - std::sin(r); });
  EXPECT_EQ(d.status, ConvergenceStatus::Stalls) << to_string(d.status);
  EXPECT_FALSE(d.message.empty());
}

using pullbounds::test::run_command;
auto run(const std::string& cmd) { return run_command(cmd); }

std::vector<std::map<std::string, std::string>> read_csv(const std::string& path, std::string* header = nullptr) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  if (header) *header = line;
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> row;
    size_t i = 0;
    for (std::string v; std::getline(ls, v, ',');) row[cols.at(i++)] = v;
    rows.push_back(row);
  }
  return rows;
}

// Nested classes (fraction in exact in peshkin) give alpha_f <= alpha_e <=
// alpha_p < 0 on (0, pi): the peshkin upper bound is the slowest to converge,
// so for every configuration peshkin upper >= exact upper >= fraction upper,
// and the reverse order for the lower distances.
TEST(Report, SmokeTableOrdersTheClassesAndKeepsTheContractColumns) {
  const std::string bin = PULLBOUNDS_BIN_DIR, src = PULLBOUNDS_SOURCE_DIR;
  const auto dir = std::filesystem::temp_directory_path() / ("pullbounds_report_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string sweep = (dir / "smoke.sweep.h5").string(), table = (dir / "smoke.h5").string();
  ASSERT_EQ(run(bin + "/pullbounds-sweep " + src + "/configs/smoke.yaml -o " + sweep).code, 0);
  ASSERT_EQ(run(bin + "/pullbounds-fit " + src + "/configs/smoke.yaml " + sweep + " -o " + table).code, 0);
  const auto r = run(bin + "/pullbounds-report SMOKE=" + table + " --out-dir " + (dir / "rep").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::string header;
  const auto cells = read_csv((dir / "rep/table1.csv").string(), &header);
  EXPECT_EQ(header.rfind("family,class,bound,mean,std,n", 0), 0u) << header;
  ASSERT_FALSE(cells.empty());
  for (const auto& c : cells) {
    EXPECT_TRUE(c.at("class") == "exact" || c.at("class") == "fraction_0.5" || c.at("class") == "peshkin");
    EXPECT_TRUE(c.at("bound") == "upper" || c.at("bound") == "lower");
  }
  const auto rows = read_csv((dir / "rep/convergence.csv").string());
  std::map<std::string, double> d;  // object/contact/class/bound -> distance
  int certified = 0;
  for (const auto& row : rows)
    if (row.at("feasible") == "1") {
      d[row.at("object") + "/" + row.at("contact") + "/" + row.at("class") + "/" + row.at("bound")] =
          std::stod(row.at("distance_samples_m"));
      // The certified curve is min(fit, cells) for the upper bound (max for
      // the lower): never slower to converge than the fit's upper distance,
      // never faster than its lower one.
      const double fit = std::stod(row.at("distance_fourier_m")), cert = std::stod(row.at("distance_certified_m"));
      if (!std::isfinite(fit)) continue;
      ASSERT_TRUE(std::isfinite(cert)) << row.at("object") << " " << row.at("bound");
      if (row.at("bound") == "upper") EXPECT_LE(cert, fit * (1 + 1e-9)) << row.at("object");
      else EXPECT_GE(cert, fit * (1 - 1e-9)) << row.at("object");
      ++certified;
    }
  EXPECT_GT(certified, 20);
  int checked = 0;
  for (const auto& [key, pesh] : d) {
    if (key.find("/peshkin/") == std::string::npos) continue;
    const std::string base = key.substr(0, key.find("/peshkin/"));
    const std::string bound = key.substr(key.rfind('/') + 1);
    const double exact = d.at(base + "/exact/" + bound);
    const double slack = 1e-6 * (1 + exact);
    if (bound == "upper") EXPECT_GE(pesh, exact - slack) << key;
    else EXPECT_LE(pesh, exact + slack) << key;
    const auto frac = d.find(base + "/fraction_0.5/" + bound);
    if (frac != d.end()) {
      if (bound == "upper") EXPECT_GE(exact, frac->second - slack) << key;
      else EXPECT_LE(exact, frac->second + slack) << key;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 2 * 7);  // (square, tri1: 3 contacts; tripod: 1 foot) x 2 bounds
  std::ifstream md((dir / "rep/table1.md").string());
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| family | bound | exact | fraction 0.5 | peshkin |"), std::string::npos) << text.str();
  std::filesystem::remove_all(dir);
}

}  // namespace

// Table I from the discretisation rows (experiments/discretization_error.h):
// on bounds linear in rho the distance is analytic, ln(90) / k for
// rho' = -k rho (rho = rho0 exp(-k s) from 90 to 1 degree), and linear
// interpolation between rows reproduces a linear curve exactly.
TEST(DiscretizationTable1, LinearBoundsGiveTheAnalyticDistances) {
  namespace pe = pullbounds::experiments;
  std::vector<pe::DiscretizationRow> rows;
  const double ks[] = {2.0, 4.0};
  for (int c = 0; c < 2; ++c)
    for (double rho : {-1.0, 0.0, 0.5, 1.0, 1.5707963267948966, 2.5}) {
      pe::DiscretizationRow r;
      r.object = "obj";
      r.family = "F";
      r.bound_class = "exact";
      r.contact = c;
      r.rho = rho;
      r.status = r.outer_status = "ok";
      const double k = ks[c];
      r.omega_hi = -k * rho;
      r.omega_lo = -2 * k * rho;
      r.outer_hi = -0.5 * k * rho;
      r.outer_lo = -3 * k * rho;
      rows.push_back(r);
    }
  rows.push_back(rows.front());  // a third configuration with an unusable row counts nowhere
  rows.back().contact = 7;
  rows.back().rho = 0.7;
  rows.back().outer_status = "failed";
  const auto t = pe::table1_from_rows(rows);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].configurations, 2);
  const double l90 = std::log(90.0);
  auto mean_sd = [&](double factor, double& mean, double& sd) {  // over k = 2, 4 of ln(90) / (factor k)
    const double a = l90 / (factor * 2.0), b = l90 / (factor * 4.0);
    mean = 0.5 * (a + b);
    sd = std::abs(a - b) / std::sqrt(2.0);
  };
  double m, s;
  mean_sd(1.0, m, s);
  EXPECT_NEAR(t[0].inner_mean[0], m, 1e-6);
  EXPECT_NEAR(t[0].inner_sd[0], s, 1e-6);
  mean_sd(2.0, m, s);
  EXPECT_NEAR(t[0].inner_mean[1], m, 1e-6);
  mean_sd(0.5, m, s);
  EXPECT_NEAR(t[0].outer_mean[0], m, 1e-6);
  mean_sd(3.0, m, s);
  EXPECT_NEAR(t[0].outer_mean[1], m, 1e-6);
  EXPECT_EQ(t[0].outer_converged[0], 2);
  EXPECT_NE(pe::table1_markdown(t).find("| F | exact | 2 |"), std::string::npos);
}
