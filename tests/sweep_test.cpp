// The sweep stage (sweep/sweep.h) and its file (table/sweep_file.h): determinism, shards, merging.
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

}  // namespace
