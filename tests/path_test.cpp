// The path file reader's rules and polylines (pullbounds/path.h).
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

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(PathFile, ReadsSegmentsAndRejectsBadLines) {
  const auto ok = pullbounds::read_path_csv(write_file("p1.csv", "d,phi\n# comment\n0.01,0.5\n\n0.02, -1e-1\n"));
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[1].length, 0.02);
  EXPECT_EQ(ok[1].heading, -0.1);
  auto message = [](const std::string& path) {
    try {
      pullbounds::read_path_csv(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string neg = write_file("p2.csv", "0.01,0\n-0.5,1\n");
  EXPECT_EQ(message(neg), neg + ":2: d = -0.5: segment lengths must be >= 0 (metres)");
  const std::string cols = write_file("p3.csv", "0.01,0,3\n");
  EXPECT_EQ(message(cols), cols + ":1: expected two columns 'd,phi' (metres, radians)");
  const std::string word = write_file("p4.csv", "0.01,north\n");
  EXPECT_EQ(message(word), word + ":1: '0.01,north' is not two numbers 'd,phi'");
  const std::string empty = write_file("p5.csv", "# nothing\n");
  EXPECT_EQ(message(empty), empty + ": no segments (expected lines 'd,phi')");
}

TEST(PathFile, PolylineGivesLengthsAndHeadings) {
  const auto s = pullbounds::segments_from_polyline({{0, 0}, {0.03, 0.04}, {0.03, 0.04}, {0.03, 0.0}});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].length, 0.05);
  EXPECT_DOUBLE_EQ(s[0].heading, std::atan2(0.04, 0.03));
  EXPECT_EQ(s[1].length, 0.0);
  EXPECT_EQ(s[1].heading, s[0].heading);
  EXPECT_DOUBLE_EQ(s[2].heading, -M_PI / 2);
}

}  // namespace
