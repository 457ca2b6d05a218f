// parallel::for_each_index carries exceptions out of the OpenMP region: every
// index runs, and the first failure in index order is rethrown whatever the
// thread count (without it, std::terminate ends the process).
#include "parallel/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>

TEST(ParallelFor, RethrowsTheFirstFailureInIndexOrderAfterEveryIndexRan) {
  for (int threads : {1, 2, 7}) {
    std::atomic<long> ran{0};
    try {
      pullbounds::parallel::for_each_index(200, threads, [&](long i) {
        ++ran;
        if (i % 50 == 13) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 13") << threads << " threads";
    }
    EXPECT_EQ(ran.load(), 200) << threads << " threads";
  }
}

TEST(ParallelFor, RunsNothingForAnEmptyRange) {
  int calls = 0;
  pullbounds::parallel::for_each_index(0, 2, [&](long) { ++calls; });
  pullbounds::parallel::for_each_index(-5, 2, [&](long) { ++calls; });
  EXPECT_EQ(calls, 0);
}
