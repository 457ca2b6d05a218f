#pragma once
// The broken-rule lists of an Options::validate() (one "Options::field =
// value: rule" line each) against the lines a test expects, in order: the
// first difference is named.

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pullbounds::testing {

inline ::testing::AssertionResult BreaksExactly(const std::vector<std::string>& got,
                                                const std::vector<std::string>& want) {
  for (size_t i = 0; i < got.size() || i < want.size(); ++i) {
    const std::string g = i < got.size() ? got[i] : "(none)", w = i < want.size() ? want[i] : "(none)";
    if (g != w) return ::testing::AssertionFailure() << "rule " << i << ": got '" << g << "', expected '" << w << "'";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace pullbounds::testing
