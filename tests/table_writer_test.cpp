// The table writer and reader (table/table_writer.h, pullbounds/table.h) on the smoke sweep.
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

#include "support/fresh_dir.h"
#include "support/smoke_fixtures.h"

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

using namespace pullbounds::testing::smoke_fixtures;

// Table::open must refuse `path` (`what`: the edit, for the message) with an
// error that contains `expected`.
void expect_refused(const fs::path& path, const std::string& expected, const std::string& what) {
  try {
    Table::open(path.string());
    ADD_FAILURE() << what << " accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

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
  h5::sign_file(path.string());  // a deliberate edit: reach the checks behind the file digest
}

// The fit stage as pullbounds-fit runs it: the fits, then the table.
void fit_and_write(const config::Config& cfg, const std::vector<model::ObjectModel>& ms, const sweep::SweepResult& sw,
                   const std::string& path, int threads) {
  table::write_table(cfg, ms, sw, fit::fit_sweep(cfg, sw, threads), path);
}

// The storage choices of h5io (groups with their links in the header, more
// than 64 links in HDF5 1.8's dense storage, matrices chunked by column,
// UTF-8 attribute names): whatever HDF5 picks, every value reads back as
// written, the links are plain and the file's digest holds.
TEST(H5io, ManyLinksColumnChunkedMatricesAndAttributesReadBack) {
  const fs::path dir = pullbounds::test::fresh_dir("h5io_storage");
  const std::string path = (dir / "storage.h5").string();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::vector<double> matrix(2 * 700);
  for (double& v : matrix) v = u(rng);
  for (size_t i = 0; i < matrix.size(); i += 7) matrix[i] = 0.0;  // zeros, as a certificate's k1
  constexpr int kGroups = 150;  // beyond the 64 links kept in a group's header
  {
    h5::File f = h5::File::create(path);
    h5::Handle many = h5::create_group(f.root(), "many");
    const h5::Node mn{many.id(), path, "many"};
    for (int i = 0; i < kGroups; ++i) {
      h5::Handle g = h5::create_group(mn, "group_" + std::to_string(1000 + i));
      const h5::Node gn{g.id(), path, "many/group"};
      h5::write_attr(gn, "a_rather_long_attribute_name", 0.25 * i);
      h5::write_doubles(gn, "values", std::vector<double>(300, 0.5 * i), {300});
    }
    h5::write_doubles(f.root(), "matrix", matrix, {700, 2});
    f.close();
  }
  h5::File r = h5::File::open_read(path);
  h5::check_plain_links(r.root());
  h5::Handle many = h5::open_group(r.root(), "many");
  const h5::Node mn{many.id(), path, "many"};
  const std::vector<std::string> names = h5::children(mn);
  ASSERT_EQ(names.size(), static_cast<size_t>(kGroups));
  for (int i = 0; i < kGroups; ++i) {
    ASSERT_EQ(names[static_cast<size_t>(i)], "group_" + std::to_string(1000 + i));
    h5::Handle g = h5::open_group(mn, names[static_cast<size_t>(i)]);
    const h5::Node gn{g.id(), path, "many/group"};
    EXPECT_EQ(h5::read_attr_double(gn, "a_rather_long_attribute_name"), 0.25 * i);
    EXPECT_EQ(h5::read_doubles(gn, "values"), std::vector<double>(300, 0.5 * i));
  }
  std::vector<hsize_t> dims;
  EXPECT_EQ(h5::read_doubles(r.root(), "matrix", &dims), matrix);
  EXPECT_EQ(dims, (std::vector<hsize_t>{700, 2}));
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
  expect_refused(cut, cut.string(), "truncated table");
  // A NaN in one dataset, and an unknown schema major.
  const fs::path bad = tmp("nan.h5");
  fs::copy_file(p, bad, fs::copy_options::overwrite_existing);
  edit_doubles(bad, "/objects/square/contact_001/exact/omega_hi", [](std::vector<double>& v) { v[3] = NAN; });
  // The digest sees the edit first, naming the file.
  expect_refused(bad, bad.string() + ": content digest mismatch", "NaN");
  // Re-signed (as a deliberate editor would): the finite-number check names the dataset.
  resign(bad);
  expect_refused(bad, "/objects/square/contact_001/exact/omega_hi: element 3 is not finite", "NaN");
  const fs::path v2 = tmp("v2.h5");
  fs::copy_file(p, v2, fs::copy_options::overwrite_existing);
  {
    auto f = h5::File::create(tmp("unused.h5").string());  // silence HDF5 auto-print
    hid_t h = H5Fopen(v2.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const h5::Node root{h, v2.string(), ""};
    h5::write_attr(root, "schema_major", int64_t{3});
    H5Fclose(h);
    h5::sign_file(v2.string());
  }
  resign(v2);
  expect_refused(v2, "schema_major = 3", "schema_major 3");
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
  expect_refused(lifted, "safe side of its outer cells", "a lifted outer cell");
  EXPECT_NE(std::system((py + lifted.string() + " --eval plate 0 exact 0.5 > /dev/null 2>&1").c_str()), 0);
  // The required attribute deleted, re-signed.
  const fs::path bare = tmp("outer_bare.h5");
  fs::copy_file(p, bare, fs::copy_options::overwrite_existing);
  {
    hid_t f = H5Fopen(bare.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(H5Adelete_by_name(f, "/objects/plate/contact_001/fraction_0.5", schema::kAttrDominates, H5P_DEFAULT), 0);
    H5Fclose(f);
    h5::sign_file(bare.string());
  }
  resign(bare);
  expect_refused(bare, "@dominates: required attribute is missing", "a table without @dominates");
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

}  // namespace
