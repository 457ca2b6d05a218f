// Seeded, deterministic fuzzing of the three readers of outside input: the
// config loader (mutations of every shipped config), the path CSV reader
// (random lines) and the table loader (byte flips and truncations of the
// shipped acrylic table). The property everywhere: refused with a one-line
// message, or accepted with finite numbers inside the documented limits;
// never a crash, a hang (ctest's timeout) or an unbounded allocation (the
// limits are checked before anything is allocated from them).
#include "config/config.h"
#include "geometry/random.h"
#include "pullbounds/path.h"
#include "pullbounds/table.h"
#include "pullbounds_internal/h5io.h"

#include "support/fresh_dir.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using pullbounds::geometry::Random;

namespace {
fs::path fresh_dir(const std::string& name) { return pullbounds::test::fresh_dir("fuzz_" + name); }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

const std::vector<std::string> kHostileNumbers{"0",     "-1",     "1e-300", "1e300", "-1e300", ".nan", "nan",
                                               ".inf",  "-.inf",  "1e12",   "-0",    "2147483648",
                                               "9.2233720368547758e18", "1e-7", "0x10", "\"\"", "[]", "{}"};

// One mutation of a YAML text: a number replaced by a hostile value, a line
// deleted or duplicated, or junk inserted.
std::string mutate(const std::string& text, Random& rng) {
  std::string s = text;
  const int kind = rng.index(5);
  if (kind <= 1) {
    std::vector<size_t> starts;
    for (size_t i = 0; i < s.size(); ++i)
      if (std::isdigit(static_cast<unsigned char>(s[i])) && (i == 0 || !std::isalnum(static_cast<unsigned char>(s[i - 1]))))
        starts.push_back(i);
    if (starts.empty()) return s;
    const size_t a = starts[static_cast<size_t>(rng.index(static_cast<int>(starts.size())))];
    size_t b = a;
    while (b < s.size() && (std::isalnum(static_cast<unsigned char>(s[b])) || s[b] == '.' || s[b] == '-' || s[b] == '+'))
      ++b;
    return s.substr(0, a) + kHostileNumbers[static_cast<size_t>(rng.index(static_cast<int>(kHostileNumbers.size())))] +
           s.substr(b);
  }
  std::vector<std::string> lines;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  if (lines.empty()) return s;
  const size_t i = static_cast<size_t>(rng.index(static_cast<int>(lines.size())));
  if (kind == 2) lines.erase(lines.begin() + static_cast<long>(i));
  else if (kind == 3) lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
  else {
    static const char* junk[] = {"{", "]", ": :", "- -", "\t", "&a *a", "!!binary x", "? ", "%YAML 9.9", "\"\\x00\""};
    lines[i].insert(static_cast<size_t>(rng.index(static_cast<int>(lines[i].size()) + 1)), junk[rng.index(10)]);
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

bool one_line(const std::string& message) { return !message.empty() && message.find('\n') == std::string::npos; }
}  // namespace

TEST(Fuzz, ConfigLoaderRefusesOrAcceptsFiniteConfigs) {
  const fs::path d = fresh_dir("config");
  fs::copy(fs::path(PULLBOUNDS_SOURCE_DIR) / "configs" / "data", d / "data");
  Random rng(20261214);
  int refused = 0, accepted = 0;
  for (const char* name : {"smoke", "acrylic", "mit", "npods"}) {
    const std::string original = slurp(fs::path(PULLBOUNDS_SOURCE_DIR) / "configs" / (std::string(name) + ".yaml"));
    ASSERT_FALSE(original.empty()) << name;
    for (int trial = 0; trial < 60; ++trial) {
      std::string text = original;
      const int edits = 1 + rng.index(3);
      for (int e = 0; e < edits; ++e) text = mutate(text, rng);
      const fs::path p = d / (std::string(name) + "_" + std::to_string(trial) + ".yaml");
      std::ofstream(p) << text;
      try {
        const auto cfg = pullbounds::config::load_config(p.string());
        ++accepted;
        for (double r : cfg.rho) ASSERT_TRUE(std::isfinite(r)) << p;
        for (const auto& o : cfg.objects) {
          ASSERT_TRUE(std::isfinite(o.grid_spacing) && o.grid_spacing > 0) << p;
          for (const auto& poly : o.outline)
            for (const auto& v : poly.vertices) ASSERT_TRUE(v.allFinite() && v.cwiseAbs().maxCoeff() <= 100.0) << p;
          for (const auto& c : o.contacts) ASSERT_TRUE(c.allFinite()) << p;
          for (const auto& c : o.cops) ASSERT_TRUE(c.allFinite()) << p;
        }
      } catch (const std::exception& e) {
        ++refused;
        EXPECT_TRUE(one_line(e.what())) << p << ": '" << e.what() << "'";
      }
      fs::remove(p);
    }
  }
  EXPECT_GT(refused, 40);   // most hostile edits are caught
  EXPECT_GT(accepted, 10);  // and harmless ones (a duplicated comment) pass
}

TEST(Fuzz, PathReaderRefusesOrReturnsBoundedSegments) {
  const fs::path d = fresh_dir("path");
  Random rng(7);
  static const char* tokens[] = {"0.01", "-0.01", "0", "1e300", "nan", "inf", "1e-320", "abc", "", " ", "3.14",
                                 "101", "1001", "-1001", "d", "phi", "#", "0x1p3", "1e5", "2,3"};
  int refused = 0, accepted = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const fs::path p = d / ("p" + std::to_string(trial) + ".csv");
    {
      std::ofstream f(p);
      const int lines = rng.index(6);
      const bool mostly_valid = trial % 2 == 0;  // valid lines with one hostile one now and then
      for (int l = 0; l < lines + (mostly_valid ? 1 : 0); ++l) {
        if (mostly_valid && rng.uniform() < 0.9) {
          f << rng.uniform(0.0, 0.05) << "," << rng.uniform(-4.0, 4.0) << "\n";
          continue;
        }
        const int cols = rng.index(4);
        for (int c = 0; c < cols; ++c) f << (c ? "," : "") << tokens[rng.index(20)];
        f << "\n";
      }
    }
    try {
      const auto segments = pullbounds::read_path_csv(p.string());
      ++accepted;
      ASSERT_FALSE(segments.empty());
      for (const auto& s : segments) {
        ASSERT_TRUE(std::isfinite(s.length) && s.length >= 0 && s.length <= 100.0) << p;
        ASSERT_TRUE(std::isfinite(s.heading) && std::abs(s.heading) <= 1000.0) << p;
      }
    } catch (const std::exception& e) {
      ++refused;
      EXPECT_TRUE(one_line(e.what())) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(p.string(), 0), 0u) << "names the file: " << e.what();
    }
  }
  EXPECT_GT(refused, 150);
  EXPECT_GT(accepted, 50);
}

TEST(Fuzz, TableLoaderRefusesDamagedBytesAndTruncations) {
  const fs::path d = fresh_dir("table");
  const std::string original = slurp(fs::path(PULLBOUNDS_SOURCE_DIR) / "tables" / "acrylic.h5");
  ASSERT_GT(original.size(), 1000u);
  Random rng(99);
  int refused = 0, accepted = 0;
  for (int trial = 0; trial < 24; ++trial) {
    std::string bytes = original;
    if (trial % 3 == 2) {
      bytes.resize(static_cast<size_t>(rng.uniform() * static_cast<double>(bytes.size())));
    } else {
      const int flips = 1 + rng.index(8);
      for (int k = 0; k < flips; ++k)
        bytes[static_cast<size_t>(rng.uniform() * static_cast<double>(bytes.size()))] ^=
            static_cast<char>(1 << rng.index(8));
    }
    const fs::path p = d / ("t" + std::to_string(trial) + ".h5");
    std::ofstream(p, std::ios::binary) << bytes;
    try {
      const auto t = pullbounds::Table::open(p.string());
      ++accepted;  // a flip in unused bytes: what loads must still be the proven table
      for (const auto& o : t.objects())
        for (size_t k = 0; k < o.contacts.size(); ++k)
          for (const auto& key : t.class_keys()) {
            const auto& c = t.curves(o.name, k, key);
            for (double r : {-3.0, -1.0, 0.5, 2.0}) ASSERT_TRUE(std::isfinite(c.upper.value(r)));
          }
    } catch (const std::exception& e) {
      ++refused;
      EXPECT_TRUE(one_line(e.what())) << e.what();
    }
    // Whether refused or accepted, the loader has closed every HDF5 object it opened.
    EXPECT_EQ(H5Fget_obj_count(static_cast<hid_t>(H5F_OBJ_ALL), H5F_OBJ_ALL), 0) << "trial " << trial;
    fs::remove(p);
  }
  EXPECT_GT(refused, 12);
  RecordProperty("accepted", accepted);
}

TEST(Fuzz, ADatasetClaimingAHugeExtentIsRefusedBeforeAllocating) {
  // A chunked dataset declared with 4e9 doubles (32 GB) and no data written:
  // the file stays tiny, and a reader must refuse it instead of allocating.
  const fs::path d = fresh_dir("huge");
  const std::string path = (d / "huge.h5").string();
  {
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[1] = {4000000000ull}, chunk[1] = {1024};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(plist, 1, chunk);
    const hid_t ds = H5Dcreate2(file, "omega", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    H5Dclose(ds);
    H5Pclose(plist);
    H5Sclose(space);
    H5Fclose(file);
  }
  ASSERT_LT(fs::file_size(path), 100000u);
  const auto f = pullbounds::h5::File::open_read(path);
  try {
    pullbounds::h5::read_doubles(f.root(), "omega");
    FAIL() << "a 4e9-element dataset was read";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 1e8 elements"), std::string::npos) << e.what();
  }
}

// The runtime silences HDF5's error printing only while its own files are
// open: a host that prints HDF5 errors (the library default, or h5py's own
// handler next to the Python module) gets its setting back, also after a
// refused table.
TEST(Fuzz, HostErrorPrintingIsRestoredAfterEveryLoad) {
  H5E_auto2_t before_func = nullptr;
  void* before_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &before_func, &before_data);
  ASSERT_NE(before_func, nullptr) << "HDF5's default is to print errors";
  const auto d = pullbounds::test::fresh_dir("fuzz_quiet");
  const std::string shipped = std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5";
  const std::string cut = (d / "cut.h5").string();
  {
    std::ifstream in(shipped, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_NO_THROW(pullbounds::Table::open(shipped));
  EXPECT_THROW(pullbounds::Table::open(cut), pullbounds::TableError);
  H5E_auto2_t after_func = nullptr;
  void* after_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &after_func, &after_data);
  EXPECT_EQ(after_func, before_func);
  EXPECT_EQ(after_data, before_data);
}
