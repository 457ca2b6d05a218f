// The simulated pulling experiment on a few trials: plans are executed
// without leaving their guaranteed bounds, the JSON carries the keys,
// options are validated with messages, and a run is deterministic.
#include "experiments/pulling_experiment.h"

#include <gtest/gtest.h>

namespace {

using namespace pullbounds;

const Table& acrylic() {
  static const Table t = Table::open(std::string(PULLBOUNDS_SOURCE_DIR) + "/tables/acrylic.h5");
  return t;
}

TEST(PullingExperiment, FewTrialsStayInsideTheirBoundsAndReachTheGoal) {
  experiments::PullingExperimentOptions o;
  o.trials = 3;
  o.seed = 11;
  o.planner.turning_radii = {0.1};
  const auto r = experiments::run_pulling_experiment(acrylic(), o);
  ASSERT_EQ(r.trials.size(), 3u);
  EXPECT_EQ(r.planned, 3);
  EXPECT_EQ(r.violations, 0);
  EXPECT_EQ(r.nodes_checked, 3 * 101);
  for (const auto& t : r.trials) {
    EXPECT_LT(t.position_error_mm, 20.0) << t.trial;    // a centimetre-scale miss would be a planner failure
    EXPECT_LT(t.orientation_error_deg, 10.0) << t.trial;
    EXPECT_GE(t.final_width_deg, 0.0);
  }
  EXPECT_EQ(r.figure.size(), 101u);
  const std::string js = experiments::pulling_json(r);
  for (const char* key : {"\"trials\": 3", "\"planned\": 3", "\"position_error_mm\": {\"mean\":",
                          "\"orientation_error_deg\": {\"mean\":", "\"final_width_deg\": {\"mean\":", "\"max\":",
                          "\"bound_violations\": 0", "\"plan_ms\": {\"median\":"})
    EXPECT_NE(js.find(key), std::string::npos) << key << "\n" << js;
  // Names are JSON strings: a path with a quote and a backslash stays one string.
  experiments::PullingExperimentResult named = r;
  named.table_path = "tables/we\"ird\\name.h5";
  EXPECT_NE(experiments::pulling_json(named).find("\"table\": \"tables/we\\\"ird\\\\name.h5\",\n"), std::string::npos)
      << experiments::pulling_json(named).substr(0, 120);
  // Deterministic: the same options give the same trials.
  const auto again = experiments::run_pulling_experiment(acrylic(), o);
  EXPECT_EQ(experiments::pulling_trials_csv(again).substr(0, 200), experiments::pulling_trials_csv(r).substr(0, 200));
  EXPECT_EQ(again.trials[2].final_pose.x, r.trials[2].final_pose.x);
}

TEST(PullingExperiment, OptionsAreValidatedWithTheirRule) {
  experiments::PullingExperimentOptions o;
  o.trials = 0;
  try {
    o.validate();
    FAIL() << "accepted trials = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "pulling experiment: trials = 0: must be >= 1");
  }
  o = {};
  o.workspace = {0.1, 0.5};
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.min_distance = 0.5;
  o.max_distance = 0.2;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
