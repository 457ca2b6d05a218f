// Sweep determinism and sharding, conservative fits, the table round trip
// through the runtime reader, corrupt-table rejection and the diff.
#include "config/config.h"
#include "fit/sweep_fits.h"
#include "support/cell_sets.h"
#include "fit/fourier_fit.h"
#include "solve/fast_solver.h"
#include "model/object_model.h"
#include "pullbounds/table.h"
#include "pullbounds/table_diff.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/h5io.h"
#include "pullbounds_internal/sha256.h"
#include "pullbounds_internal/table_digest.h"
#include "sweep/sweep.h"
#include "table/sweep_file.h"
#include "table/table_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace pullbounds;

namespace {
// Re-signs a table after a deliberate edit, so that a test reaches the checks behind the digest.
void resign(const std::filesystem::path& path) { h5::write_content_digest(path.string()); }
// Edits a float64 dataset of a table in place (a deliberate damage; the digest then no longer matches).
template <class Edit>
void edit_doubles(const std::filesystem::path& path, const char* dataset, Edit edit) {
  hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  hid_t space = H5Dget_space(d);
  std::vector<double> v(static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
  H5Sclose(space);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  edit(v);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  H5Fclose(f);
}
}  // namespace

namespace {
const config::Config& smoke() {
  static const config::Config cfg = config::load_config(std::string(PULLBOUNDS_SOURCE_DIR) + "/configs/smoke.yaml");
  return cfg;
}
const std::vector<model::ObjectModel>& models() {
  static const auto m = model::build_models(smoke());
  return m;
}
// The smoke sweep at 2 threads: ctest's smoke_sweep_fixture writes it once
// per run with pullbounds-sweep (PULLBOUNDS_SMOKE_SWEEP); without it (the
// binary run by hand) it is computed here. A file of another config is refused.
const sweep::SweepResult& full_sweep() {
  static const auto r = [] {
    const char* path = std::getenv("PULLBOUNDS_SMOKE_SWEEP");
    if (!path || !fs::exists(path)) return sweep::run_sweep(smoke(), models(), sweep::Shard{}, 2);
    return table::read_sweep(path, smoke());
  }();
  return r;
}
// The fit stage as pullbounds-fit runs it: the fits, then the table.
void fit_and_write(const config::Config& cfg, const std::vector<model::ObjectModel>& ms, const sweep::SweepResult& sw,
                   const std::string& path, int threads) {
  table::write_table(cfg, ms, sw, fit::fit_sweep(cfg, sw, threads), path);
}
fs::path tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pullbounds_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}
std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(Sweep, BitIdenticalAtAnyThreadCount) {
  const auto one = sweep::run_sweep(smoke(), models(), sweep::Shard{}, 1);
  const auto& two = full_sweep();
  ASSERT_EQ(one.tasks.size(), two.tasks.size());
  for (size_t t = 0; t < one.tasks.size(); ++t) {
    EXPECT_EQ(one.tasks[t].omega_lo, two.tasks[t].omega_lo) << t;
    EXPECT_EQ(one.tasks[t].omega_hi, two.tasks[t].omega_hi) << t;
    EXPECT_EQ(one.tasks[t].status, two.tasks[t].status) << t;
  }
}

TEST(Sweep, RecordsTheEmptyClassAndKeepsGoing) {
  // smoke's tri1 has a corner contact where fraction 0.5 is empty under press-pull.
  int infeasible = 0, ok = 0;
  for (const auto& t : full_sweep().tasks) (t.status.front() == BoundStatus::InfeasibleClass ? infeasible : ok) += 1;
  EXPECT_GE(infeasible, 1);
  EXPECT_GT(ok, infeasible);
}

TEST(Sweep, ShardsMergeIntoExactlyTheSingleRunFile) {
  const fs::path single = tmp("single.h5"), merged = tmp("merged.h5");
  table::write_sweep(smoke(), full_sweep(), single.string());
  std::vector<sweep::SweepResult> parts;
  for (int k = 0; k < 3; ++k) {
    const fs::path p = tmp("shard" + std::to_string(k) + ".h5");
    table::write_sweep(smoke(), sweep::run_sweep(smoke(), models(), sweep::Shard{k, 3}, 1), p.string());
    parts.push_back(table::read_sweep(p.string(), smoke()));
  }
  table::write_sweep(smoke(), sweep::merge(parts), merged.string());
  EXPECT_EQ(bytes(single), bytes(merged));
  // A missing shard is an error, not a silent hole.
  parts.pop_back();
  EXPECT_THROW(sweep::merge(parts), std::invalid_argument);
}

TEST(Fit, LeastSquaresRecoversAnExactSeries) {
  std::vector<double> rho, y;
  for (int i = 0; i < 101; ++i) {
    rho.push_back(-M_PI + 2 * M_PI * i / 100);
    y.push_back(0.3 + 2 * std::cos(rho.back()) - 1.5 * std::sin(3 * rho.back()));
  }
  config::FitOptions o;
  o.method = config::FitMethod::LeastSquares;
  o.tolerance = 1e-9;
  const auto f = fit::fit_curve(rho, y, rho, y, fit::Side::Upper, o);
  ASSERT_TRUE(f.usable()) << fit::to_string(f.status) << ": " << f.message;
  EXPECT_EQ(f.series.order(), 3);
  EXPECT_NEAR(f.series.a[1], 2.0, 1e-12);
  EXPECT_NEAR(f.series.b[3], -1.5, 1e-12);
}

// A curve with the corners of the real bounds: slope -30 left of 0 and -8
// right of it (and corners at +-pi). The conservative fit must be safe on a
// fine grid, vanish at 0, and recover the slope jump through kink_zero; a
// pure series cannot be safe and vanish at once.
TEST(Fit, ConservativeFitCapturesTheKinkAtTheEquilibrium) {
  auto curve = [](double r) {
    const double s = std::sin(r), h = std::abs(std::sin(0.5 * r));
    return -19.0 * s + 22.0 * h - 9.0 * std::abs(std::cos(0.5 * r)) + 9.0 + 0.7 * std::sin(2 * r) * h;
  };
  std::vector<double> rho, y, rc, yc;
  for (int i = 0; i <= 200; ++i) {
    rho.push_back(-M_PI + 2 * M_PI * i / 200);
    y.push_back(curve(rho.back()));
  }
  for (int i = 0; i <= 800; ++i) {
    rc.push_back(-M_PI + 2 * M_PI * i / 800);
    yc.push_back(curve(rc.back()));
  }
  config::FitOptions o;
  o.tolerance = 0.05;
  o.max_order = 12;
  const auto f = fit::fit_curve(rho, y, rc, yc, fit::Side::Upper, o);
  ASSERT_TRUE(f.usable()) << fit::to_string(f.status) << ": " << f.message;
  EXPECT_TRUE(f.safe());
  EXPECT_TRUE(f.within_tolerance);
  EXPECT_LT(std::abs(f.series.value(0.0)), 1e-12);
  for (int i = -20000; i <= 20000; ++i) {
    const double r = M_PI * i / 20000.0;
    EXPECT_GE(f.series.value(r), curve(r) - 2e-3) << r;
  }
  // One-sided slopes at 0 of the fit: d/drho (kink_zero |sin(rho/2)|) jumps by kink_zero.
  const double h = 1e-7;
  const double jump = (f.series.value(h) - f.series.value(0)) / h - (f.series.value(0) - f.series.value(-h)) / h;
  EXPECT_NEAR(jump, 22.0, 0.5);
  EXPECT_NEAR(f.series.kink_zero, 22.0, 0.5);
}

TEST(Fit, ConservativeFitsStayOnTheSafeSideOfEveryCheckPoint) {
  const auto& r = full_sweep();
  const int factor = r.check_factor;
  int fitted = 0;
  for (const auto& t : r.tasks) {
    if (t.status.front() != BoundStatus::Ok) continue;
    std::vector<double> lo, hi;
    for (size_t j = 0; j < t.omega_lo.size(); j += static_cast<size_t>(factor)) {
      lo.push_back(t.omega_lo[j]);
      hi.push_back(t.omega_hi[j]);
    }
    const auto up = fit::fit_curve(smoke().rho, hi, r.rho_dense, t.omega_hi, fit::Side::Upper, smoke().fit);
    const auto dn = fit::fit_curve(smoke().rho, lo, r.rho_dense, t.omega_lo, fit::Side::Lower, smoke().fit);
    ASSERT_TRUE(up.usable() && dn.usable());
    for (size_t j = 0; j < r.rho_dense.size(); ++j) {
      EXPECT_GE(up.series.value(r.rho_dense[j]), t.omega_hi[j] - 1e-9);
      EXPECT_LE(dn.series.value(r.rho_dense[j]), t.omega_lo[j] + 1e-9);
    }
    EXPECT_LE(up.max_violation_check, 1e-9);
    // The equilibrium is kept exactly.
    EXPECT_LT(std::abs(up.series.value(0.0)), 1e-12);
    EXPECT_LT(std::abs(dn.series.value(0.0)), 1e-12);
    ++fitted;
  }
  EXPECT_GT(fitted, 10);
}

TEST(Fit, EquilibriumWeightTightensTheFitNearTheEquilibriumAndStaysProven) {
  // A synthetic upper-bound curve shaped like the exact class's: y = -k sin(rho)
  // near the equilibrium and steep steps of height H at |rho| = 2 (a COR
  // passing a support point). Cells: exact (k1 = -k) for |rho| < 1.5, where y
  // is -k sin(rho) to 1e-10; elsewhere the max of y over the cell plus 1e-3.
  // So near 0 the cells are tight and what is left is the fit's own error
  // (the steps' ringing): the weighted fit's mean relative error on [1, 45]
  // degrees (log-spaced, where the distance to convergence is decided) must
  // be below 0.8 of the plain least-squares one's (measured 0.5-0.72: the
  // ringing is only moved, K = 30 is the limit), and both must be proven over
  // every cell.
  auto sigmoid = [](double x) { return 1.0 / (1.0 + std::exp(-x)); };
  for (double k : {5.0, 20.0})
    for (double H : {10.0, 30.0}) {
      auto y_of = [&](double r) {
        return -k * std::sin(r) + H * (sigmoid((r - 2.0) / 0.02) + sigmoid((-r - 2.0) / 0.02));
      };
      std::vector<double> rho, y, cell_rho, cell_cert;
      std::vector<int32_t> status;
      for (int i = 0; i <= 200; ++i) rho.push_back(-M_PI + 2.0 * M_PI * i / 200.0);
      rho.back() = M_PI;
      for (double r : rho) y.push_back(y_of(r));
      for (int i = 0; i <= 800; ++i) cell_rho.push_back(-M_PI + 2.0 * M_PI * i / 800.0);
      cell_rho.back() = M_PI;
      cell_rho[400] = 0.0;
      for (int c = 0; c < 800; ++c) {
        const double a = cell_rho[c], b = cell_rho[c + 1];
        if (std::max(std::abs(a), std::abs(b)) < 1.5) {
          cell_cert.insert(cell_cert.end(), {a == 0.0 || b == 0.0 ? 0.0 : 1e-10, -k});
        } else {
          double m = -1e300;
          for (int j = 0; j <= 64; ++j) m = std::max(m, y_of(a + (b - a) * j / 64.0));
          cell_cert.insert(cell_cert.end(), {m + 1e-3, 0.0});
        }
        status.push_back(0);
      }
      const CellSet cells = pullbounds::testing::cells_of(cell_rho, cell_cert, status);
      double err[2];
      for (int weighted = 0; weighted < 2; ++weighted) {
        fit::FitOptions o;
        o.equilibrium_weight = weighted ? 0.1 : 0.0;
        const auto f = fit::fit_curve(rho, y, rho, y, fit::Side::Upper, o, &cells);
        ASSERT_TRUE(f.usable()) << fit::to_string(f.status) << ": " << f.message;
        double sum = 0;
        for (int j = 0; j < 40; ++j) {
          const double r = (M_PI / 180.0) * std::pow(45.0, j / 39.0);
          sum += std::abs(f.series.value(r) - y_of(r)) / std::abs(y_of(r));
        }
        err[weighted] = sum / 40;
      }
      EXPECT_LT(err[1], 0.8 * err[0]) << "k " << k << " H " << H << ": relative error plain " << err[0]
                                      << ", weighted " << err[1];
    }
}

TEST(Table, RoundTripThroughTheRuntimeReader) {
  const fs::path p = tmp("smoke.h5");
  fit_and_write(smoke(), models(), full_sweep(), p.string(), 2);
  const Table t = Table::open(p.string());
  EXPECT_EQ(t.schema_major(), 2);
  EXPECT_EQ(t.config_text(), smoke().text);
  ASSERT_EQ(t.objects().size(), smoke().objects.size());
  const auto tasks = sweep::enumerate_tasks(smoke());
  for (size_t i = 0; i < tasks.size(); ++i) {
    const auto& ti = tasks[i];
    const auto& c = t.curves(smoke().objects[ti.object].name, ti.contact, smoke().classes[ti.bound_class].key());
    const auto& r = full_sweep().tasks[i];
    for (size_t j = 0; j < c.omega_hi.size(); ++j) {
      EXPECT_EQ(c.omega_hi[j], r.omega_hi[j * static_cast<size_t>(full_sweep().check_factor)]);  // bit-exact
      if (c.feasible) {
        EXPECT_GE(c.upper.value(smoke().rho[j]), c.omega_hi[j] - 1e-9);
        EXPECT_LE(c.lower.value(smoke().rho[j]), c.omega_lo[j] + 1e-9);
      }
    }
  }
  EXPECT_THROW(t.curves("nosuch", 0, "exact"), TableError);
  // Same content, same bytes.
  const fs::path again = tmp("smoke_again.h5");
  fit_and_write(smoke(), models(), full_sweep(), again.string(), 1);
  EXPECT_EQ(bytes(p), bytes(again));
  const TableDiffReport same = diff_tables(t, Table::open(again.string()), 0.0);
  EXPECT_EQ(same.beyond_count, 0u);
  EXPECT_GT(same.compared, 100u);
}

TEST(Table, CorruptAndForeignTablesAreRejectedWithTheirName) {
  const fs::path p = tmp("smoke_c.h5");
  fit_and_write(smoke(), models(), full_sweep(), p.string(), 2);
  // Truncated file.
  const fs::path cut = tmp("truncated.h5");
  const std::string all = bytes(p);
  std::ofstream(cut, std::ios::binary) << all.substr(0, all.size() / 2);
  try {
    Table::open(cut.string());
    FAIL() << "truncated table accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
  }
  // A NaN in one dataset, and an unknown schema major.
  const fs::path bad = tmp("nan.h5");
  fs::copy_file(p, bad, fs::copy_options::overwrite_existing);
  edit_doubles(bad, "/objects/square/contact_001/exact/omega_hi", [](std::vector<double>& v) { v[3] = NAN; });
  // The digest sees the edit first, naming the file.
  try {
    Table::open(bad.string());
    FAIL() << "NaN accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ": content digest mismatch"), std::string::npos) << e.what();
  }
  // Re-signed (as a deliberate editor would): the finite-number check names the dataset.
  resign(bad);
  try {
    Table::open(bad.string());
    FAIL() << "NaN accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find("/objects/square/contact_001/exact/omega_hi: element 3 is not finite"),
              std::string::npos)
        << e.what();
  }
  const fs::path v2 = tmp("v2.h5");
  fs::copy_file(p, v2, fs::copy_options::overwrite_existing);
  {
    auto f = h5::File::create(tmp("unused.h5").string());  // silence HDF5 auto-print
    hid_t h = H5Fopen(v2.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const h5::Node root{h, v2.string(), ""};
    h5::write_attr(root, "schema_major", int64_t{3});
    H5Fclose(h);
  }
  resign(v2);
  try {
    Table::open(v2.string());
    FAIL() << "schema 2 accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find("schema_major = 3"), std::string::npos) << e.what();
  }
}

// fit.dominate = outer (docs/theory.md §10): the sweep adds outer cells of the
// continuous object, the fits dominate them and the inner cells, the table
// says so (schema 2.2) and every loader re-proves both; a lifted outer cell or
// a missing `dominates` attribute is refused by the C++ and Python readers.
TEST(Table, OuterDominatedFitsHoldForTheContinuousObjectAndAreReproven) {
  const config::Config cfg = config::parse_config(R"(name: outer_smoke
rho: {count: 9}
classes: [exact, "fraction:0.5"]
solver: {method: fast, tolerance: 1.0e-10}
fit: {method: conservative, tolerance: 0.5, max_order: 8, check_factor: 2, dominate: outer}
objects:
  - name: plate
    outline: {type: rectangle, width: 0.06, height: 0.04}
    grid_spacing: 0.01
    cop: {rule: centroid}
    contacts: {rule: points, points: [[0.0, 0.02], [0.03, -0.01]]}
)", "outer_smoke.yaml");
  ASSERT_EQ(cfg.fit.dominate, fit::Dominates::Outer);
  const auto ms = model::build_models(cfg);
  const sweep::SweepResult one = sweep::run_sweep(cfg, ms, sweep::Shard{}, 1);
  const sweep::SweepResult two = sweep::run_sweep(cfg, ms, sweep::Shard{}, 2);
  long inside = 0;
  for (size_t t = 0; t < two.tasks.size(); ++t) {
    const auto& r = two.tasks[t];
    const CellSet& oc = r.outer;
    ASSERT_FALSE(oc.empty());
    EXPECT_EQ(oc.upper, one.tasks[t].outer.upper);  // bit-identical at any thread count
    EXPECT_EQ(oc.lower, one.tasks[t].outer.lower);
    EXPECT_GT(oc.rho.size(), cfg.rho.size());  // split next to the zeros
    if (sweep::enumerate_tasks(cfg)[t].bound_class != 0) continue;
    // Exact class: the discrete interval lies inside the continuous one (docs/theory.md §10).
    for (size_t j = 0; j < two.rho_dense.size(); ++j) {
      const double x = two.rho_dense[j];
      for (size_t c = 0; c < oc.size(); ++c) {
        if (x < oc.rho[c] || x > oc.rho[c + 1] || !oc.certified(c)) continue;
        const double slack = 1e-9 * (1.0 + std::abs(r.omega_hi[j]) + std::abs(r.omega_lo[j]));
        EXPECT_GE(oc.upper[2 * c] + oc.upper[2 * c + 1] * std::sin(x), r.omega_hi[j] - slack) << "rho " << x;
        EXPECT_LE(oc.lower[2 * c] + oc.lower[2 * c + 1] * std::sin(x), r.omega_lo[j] + slack) << "rho " << x;
        ++inside;
      }
    }
  }
  EXPECT_GT(inside, 30);
  const fs::path p = tmp("outer.h5");
  fit_and_write(cfg, ms, two, p.string(), 2);
  const Table t = Table::open(p.string());
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const auto& obj : t.objects())
    for (const auto& c : obj.contacts)
      for (const auto& b : c.classes) {
        ASSERT_TRUE(b.feasible) << b.class_key;
        EXPECT_EQ(b.dominates, Dominates::Outer);
        const CellSet& oc = b.outer_cells;
        ASSERT_GE(oc.rho.size(), 2u);
        for (int k = 0; k < 500; ++k) {
          const double x = k < 40 ? std::pow(10.0, -8.0 + 0.2 * k) * (k % 2 ? 1 : -1) : u(rng);
          const auto it = std::upper_bound(oc.rho.begin(), oc.rho.end(), x);
          const size_t cc = static_cast<size_t>(std::max<long>(0, (it - oc.rho.begin()) - 1));
          if (cc >= oc.size() || !oc.certified(cc)) continue;
          EXPECT_GE(b.upper.value(x), oc.upper[2 * cc] + oc.upper[2 * cc + 1] * std::sin(x) - 1e-9);
          EXPECT_LE(b.lower.value(x), oc.lower[2 * cc] + oc.lower[2 * cc + 1] * std::sin(x) + 1e-9);
        }
      }
  const std::string py = "/usr/bin/python3 " + std::string(PULLBOUNDS_SOURCE_DIR) + "/tools/read_table.py ";
  EXPECT_EQ(std::system((py + p.string() + " --eval plate 0 exact 0.5 > /dev/null").c_str()), 0);
  // An outer cell lifted above the fit, re-signed: refused by both readers.
  const fs::path lifted = tmp("outer_lifted.h5");
  fs::copy_file(p, lifted, fs::copy_options::overwrite_existing);
  edit_doubles(lifted, "/objects/plate/contact_000/exact/outer_upper",
               [](std::vector<double>& v) { v[2 * (v.size() / 4)] += 5.0; });  // k0 of a middle cell, +5 rad/m
  resign(lifted);
  try {
    Table::open(lifted.string());
    FAIL() << "a lifted outer cell was accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find("safe side of its outer cells"), std::string::npos) << e.what();
  }
  EXPECT_NE(std::system((py + lifted.string() + " --eval plate 0 exact 0.5 > /dev/null 2>&1").c_str()), 0);
  // The required attribute deleted, re-signed.
  const fs::path bare = tmp("outer_bare.h5");
  fs::copy_file(p, bare, fs::copy_options::overwrite_existing);
  {
    hid_t f = H5Fopen(bare.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(H5Adelete_by_name(f, "/objects/plate/contact_001/fraction_0.5", schema::kAttrDominates, H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  resign(bare);
  try {
    Table::open(bare.string());
    FAIL() << "a table without @dominates was accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find("@dominates: required attribute is missing"), std::string::npos) << e.what();
  }
  EXPECT_NE(std::system((py + bare.string() + " --eval plate 0 exact 0.5 > /dev/null 2>&1").c_str()), 0);
}

TEST(Table, PythonReaderAgreesWithTheRuntime) {
  const fs::path p = tmp("smoke_py.h5");
  fit_and_write(smoke(), models(), full_sweep(), p.string(), 2);
  const Table t = Table::open(p.string());
  const std::vector<double> rho{-3.0, -1.234, -0.1, 0.0, 0.4, 2.5, 3.1};
  std::string cmd = "/usr/bin/python3 " + std::string(PULLBOUNDS_SOURCE_DIR) + "/tools/read_table.py " + p.string() +
                    " --eval tri1 0 exact";
  for (double r : rho) cmd += " " + std::to_string(r);
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  const auto& c = t.curves("tri1", 0, "exact");
  char line[512];
  size_t n = 0;
  while (fgets(line, sizeof line, pipe)) {
    double r, up, lo;
    ASSERT_EQ(std::sscanf(line, "%lf,%lf,%lf", &r, &up, &lo), 3) << line;
    EXPECT_NEAR(up, c.upper.value(r), 1e-12);
    EXPECT_NEAR(lo, c.lower.value(r), 1e-12);
    ++n;
  }
  EXPECT_EQ(pclose(pipe), 0);
  EXPECT_EQ(n, rho.size());
}

TEST(Table, DiffNamesWhatChangedAndByHowMuch) {
  const fs::path p = tmp("smoke_d.h5"), q = tmp("smoke_d2.h5");
  fit_and_write(smoke(), models(), full_sweep(), p.string(), 2);
  fs::copy_file(p, q, fs::copy_options::overwrite_existing);
  edit_doubles(q, "/objects/square/contact_001/exact/omega_hi", [](std::vector<double>& v) { v[3] += 1e-6; });
  resign(q);  // a sample moved upwards stays on the safe side: only the digest would refuse it
  const auto r = diff_tables(Table::open(p.string()), Table::open(q.string()), 1e-9);
  ASSERT_EQ(r.beyond_count, 1u);
  EXPECT_EQ(r.beyond[0].where.rfind("square/contact_001/exact/omega_hi[3]", 0), 0u) << r.beyond[0].where;
  EXPECT_NEAR(r.beyond[0].delta, 1e-6, 1e-12);
  EXPECT_EQ(diff_tables(Table::open(p.string()), Table::open(q.string()), 1e-5).beyond_count, 0u);
  // The CLI: exit 3 (a valid negative answer) beyond the tolerance, 1 for an unreadable table.
  const std::string cmd = std::string(PULLBOUNDS_BIN_DIR) + "/pullbounds-diff " + p.string() + " " + q.string();
  EXPECT_EQ(WEXITSTATUS(std::system((cmd + " > /dev/null").c_str())), 3);
  EXPECT_EQ(WEXITSTATUS(std::system((cmd + " --tol 1e-5 > /dev/null").c_str())), 0);
  const std::string missing = std::string(PULLBOUNDS_BIN_DIR) + "/pullbounds-diff " + p.string() + " /nonexistent.h5";
  EXPECT_EQ(WEXITSTATUS(std::system((missing + " > /dev/null 2>&1").c_str())), 1);
}

TEST(Solver, FastOptionsValidateThemselves) {
  EXPECT_TRUE(solve::FastOptions{}.validate().empty());
  solve::FastOptions o;
  o.tolerance = 0.0;
  o.max_evaluations = 0;
  const auto broken = o.validate();
  ASSERT_EQ(broken.size(), 2u);
  EXPECT_EQ(broken[0], "FastOptions::tolerance = 0: must be in [1e-14, 1] rad/m");
  EXPECT_EQ(broken[1], "FastOptions::max_evaluations = 0: must be in 1..100000");
  EXPECT_THROW(solve::FastSolver{o}, std::invalid_argument);
}

TEST(Fit, OptionsValidateThemselves) {
  EXPECT_TRUE(fit::FitOptions{}.validate().empty());
  fit::FitOptions o;
  o.tolerance = -1;
  o.min_order = 40;
  o.max_order = 30;
  o.check_factor = 0;
  o.equilibrium_weight = -0.5;
  const auto broken = o.validate();
  ASSERT_EQ(broken.size(), 4u);
  EXPECT_EQ(broken[0], "FitOptions::tolerance = -1: must be > 0 rad/m");
  EXPECT_EQ(broken[1], "FitOptions::min_order = 40: must be <= max_order (30)");
  EXPECT_EQ(broken[2], "FitOptions::check_factor = 0: must be in 1..64");
  EXPECT_EQ(broken[3], "FitOptions::equilibrium_weight = -0.5: must be in [0, 100]");
  const std::vector<double> rho{-1, 0, 1}, y{0, 0, 0};
  EXPECT_THROW(fit::fit_curve(rho, y, rho, y, fit::Side::Upper, o), std::invalid_argument);
}
