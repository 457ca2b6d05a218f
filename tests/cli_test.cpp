// The stage binaries as other tools call them: exit codes, one-line errors,
// the query JSON keys, atomic outputs.
#include "pullbounds/build_info.h"
#include "pullbounds_internal/h5io.h"
#include "cli.h"
#include "support/fresh_dir.h"
#include "support/run_command.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <random>
#include <cstdio>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iterator>
#include <memory>
#include <string>
#include <algorithm>
#include <sys/wait.h>
#include <unistd.h>

namespace {
using pullbounds::test::RunResult;
RunResult run(const std::string& cmd) { return pullbounds::test::run_command(cmd); }

std::string bin(const std::string& name) { return std::string(PULLBOUNDS_BIN_DIR) + "/" + name; }
std::string src(const std::string& rel) { return std::string(PULLBOUNDS_SOURCE_DIR) + "/" + rel; }

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("pullbounds_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}
}  // namespace

TEST(QueryCli, PrintsOneJsonLineWithTheContractKeys) {
  const auto d = temp_dir();
  const std::string csv = (d / "support.csv").string();
  const RunResult r = run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                    " --object square --contact 1 --rho 0.7 --class exact --support-csv " + csv);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  for (const char* key : {"\"omega_lo\":", "\"omega_hi\":", "\"n_points\":", "\"cop\":[", "\"contact\":[", "\"seconds\":"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
  std::ifstream f(csv);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header, "x,y");
  int lines = 0;
  for (std::string l; std::getline(f, l);) ++lines;
  const auto pos = r.out.find("\"n_points\":");
  EXPECT_EQ(lines, std::stoi(r.out.substr(pos + 11)));
}

// --outer: the continuous object's interval contains the inner one (exact
// class); the inner keys keep their meaning; the CSV gains three columns.
TEST(QueryCli, OuterAddsTheContinuousObjectsBoundsFromOutside) {
  const auto d = temp_dir();
  const RunResult r = run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                          " --object square --contact 1 --rho 0.7,-2.1 --class exact --outer");
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    auto value = [&](const std::string& key) {
      const auto p = line.find("\"" + key + "\":");
      EXPECT_NE(p, std::string::npos) << key << " in " << line;
      return std::stod(line.substr(p + key.size() + 3));
    };
    EXPECT_NE(line.find("\"outer_status\":\"ok\""), std::string::npos) << line;
    EXPECT_LE(value("outer_lo"), value("omega_lo"));
    EXPECT_GE(value("outer_hi"), value("omega_hi"));
    EXPECT_LT(value("outer_hi") - value("outer_lo"), 2.0 * (value("omega_hi") - value("omega_lo")) + 1.0) << line;
  }
  EXPECT_EQ(n, 2);
  const std::string csv = (d / "q.csv").string();
  const RunResult c = run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                          " --object square --contact 1 --rho 0.7 --class exact --outer --csv " + csv);
  ASSERT_EQ(c.code, 0) << c.out;
  std::ifstream f(csv);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header, "rho,status,omega_lo,omega_hi,outer_status,outer_lo,outer_hi");
  const RunResult bad = run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                            " --object square --contact 1 --rho 0.7 --class exact --outer-tolerance 1e-3");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--outer-tolerance goes with --outer"), std::string::npos) << bad.out;
}

// pullbounds-outer: the CSV contract, and for the exact and Peshkin classes
// every row's outer interval contains its inner one.
TEST(OuterCli, WritesTheContractColumnsAndOuterContainsInner) {
  const auto d = temp_dir();
  const std::string csv = (d / "o.csv").string(), md = (d / "o.md").string();
  const RunResult r = run(bin("pullbounds-outer") + " " + src("configs/smoke.yaml") + " -o " + csv + " --summary " +
                          md + " --every 7 --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "object,family,contact,class,rho,status,omega_lo,omega_hi,outer_status,outer_lo,outer_hi,"
                  "outer_evaluations,outer_seconds");
  int rows = 0, checked = 0;
  while (std::getline(f, line)) {
    ++rows;
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    ASSERT_GE(c.size(), 11u) << line;
    if (c[3] == "fraction_0.5" || c[5] != "ok" || c[8] != "ok") continue;
    EXPECT_LE(std::stod(c[9]), std::stod(c[6]) + 1e-9) << line;
    EXPECT_GE(std::stod(c[10]), std::stod(c[7]) - 1e-9) << line;
    ++checked;
  }
  EXPECT_GT(rows, 20);
  EXPECT_GT(checked, 10);
  std::ifstream m(md);
  std::stringstream all;
  all << m.rdbuf();
  EXPECT_NE(all.str().find("| SMOKE | exact |"), std::string::npos) << all.str();
}

TEST(QueryCli, ReferenceSolverIsSelectable) {
  const RunResult r = run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                    " --object tri1 --contact 0 --rho -1.1 --class fraction:0.5 --solver reference");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"solver\":\"reference\""), std::string::npos);
}

TEST(QueryCli, BadArgumentsGiveOneLineAndExitTwo) {
  const RunResult r = run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                    " --object nosuch --contact 0 --rho 0 --class exact");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out.rfind("pullbounds-query: error: --object 'nosuch': no such object", 0), 0u) << r.out;
  const RunResult c = run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                    " --object square --contact 0 --rho 0 --class fraction:2");
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.out.find("fraction must lie in (0, 1]"), std::string::npos) << c.out;
}

TEST(DiscretizeCli, WritesTheGeometryAndLeavesNothingOnFailure) {
  const auto d = temp_dir();
  const std::string out = (d / "smoke.h5").string();
  const RunResult ok = run(bin("pullbounds-discretize") + " " + src("configs/smoke.yaml") + " -o " + out);
  ASSERT_EQ(ok.code, 0) << ok.out;
  {
    auto f = pullbounds::h5::File::open_read(out);
    auto objects = pullbounds::h5::open_group(f.root(), "objects");
    const pullbounds::h5::Node on{objects.id(), out, "/objects"};
    EXPECT_EQ(pullbounds::h5::children(on), (std::vector<std::string>{"square", "tri1", "tripod"}));
    auto sq = pullbounds::h5::open_group(on, "square");
    std::vector<hsize_t> dims;
    pullbounds::h5::read_doubles({sq.id(), out, "/objects/square"}, "support", &dims);
    ASSERT_EQ(dims.size(), 2u);
    EXPECT_EQ(dims[1], 2u);
  }
  // A bad config: exit 1, one line naming file:line, no output file written.
  const std::string bad = (d / "bad.yaml").string();
  {
    std::ifstream in(src("configs/smoke.yaml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("grid_spacing: 0.012"), 19, "grid_spacing: -0.012");
    std::ofstream(bad) << text;
  }
  const std::string out2 = (d / "bad.h5").string();
  const RunResult fail = run(bin("pullbounds-discretize") + " " + bad + " -o " + out2);
  EXPECT_EQ(fail.code, 1);
  EXPECT_NE(fail.out.find(bad + ":"), std::string::npos) << fail.out;
  EXPECT_NE(fail.out.find("defaults.grid_spacing = -0.012: must be > 0"), std::string::npos) << fail.out;
  EXPECT_EQ(std::count(fail.out.begin(), fail.out.end(), '\n'), 1);
  EXPECT_FALSE(std::filesystem::exists(out2));
  for (const auto& e : std::filesystem::directory_iterator(d))
    EXPECT_EQ(e.path().string().find(".pullbounds-tmp."), std::string::npos) << e.path();
}

TEST(SimulateCli, WritesTheContractCsvWithTheTruthInsideTheBounds) {
  const auto d = temp_dir();
  const std::string out = (d / "run.csv").string();
  const RunResult r = run(bin("pullbounds-simulate") + " --table " + src("tables/acrylic.h5") +
                          " --object acrylic --contact 1 --class fraction:0.25 --path " +
                          src("configs/paths/s_curve.csv") + " --start 0.1,0.2,-1.0 --distribution extreme:4 -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("0 of 61 nodes outside the bounds"), std::string::npos) << r.out;
  std::ifstream f(out);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "s,x,y,theta_true,lower,upper");
  int rows = 0;
  double s = 0, x = 0, y = 0, th = 0, lo = 0, up = 0;
  while (std::getline(f, line)) {
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &s, &x, &y, &th, &lo, &up), 6) << line;
    if (rows == 0) {
      EXPECT_EQ(s, 0.0);
      EXPECT_EQ(x, 0.1);
      EXPECT_EQ(y, 0.2);
      EXPECT_EQ(th, -1.0);
    }
    EXPECT_LE(lo, th + 1e-6);
    EXPECT_GE(up, th - 1e-6);
    ++rows;
  }
  EXPECT_EQ(rows, 61);       // the start and 60 segment ends
  EXPECT_NEAR(s, 0.60, 1e-12);  // 60 segments of 1 cm
}

TEST(SimulateCli, BadInputGivesOneLineAndNoOutput) {
  const auto d = temp_dir();
  const std::string out = (d / "bad.csv").string();
  const std::string base = bin("pullbounds-simulate") + " --table " + src("tables/acrylic.h5") +
                           " --object acrylic --class exact --start 0,0,0 -o " + out;
  const std::string path = " --path " + src("configs/paths/s_curve.csv");
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  const std::string bad_path = (d / "neg.csv").string();
  std::ofstream(bad_path) << "0.01,0\n-0.02,0\n";
  for (const Case& c : std::vector<Case>{
           {" --contact 9" + path, 2, "--contact = '9': must be in 0..7"},
           {" --contact 1e300" + path, 2, "--contact = '1e300': must be in 0..7"},
           {" --contact 0" + path + " --distribution gauss", 2, "--distribution 'gauss': expected uniform, random:SEED or extreme:SEED"},
           {" --contact 0 --path " + bad_path, 1, bad_path + ":2: d = -0.02: segment lengths must be >= 0 (metres)"},
           {" --contact 0" + path + " --start-bounds 0.1,0.2", 2, "--start-bounds must contain the start theta"},
       }) {
    const RunResult r = run(base + c.args);
    EXPECT_EQ(r.code, c.code) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << r.out;
    if (c.code == 1) {  // one line; a usage error (2) is followed by the usage text
      EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    }
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

TEST(PlanCli, PrintsTheContractJsonAndWritesThePlan) {
  const auto d = temp_dir();
  const std::string out = (d / "plan.csv").string();
  const RunResult r = run(bin("pullbounds-plan") + " --table " + src("tables/acrylic.h5") +
                          " --start 0.25,0.25,0.3 --goal 0.5,0.35,1.2 --workspace 0.91,0.61 --class fraction:0.25"
                          " --radii 0.1 -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  for (const char* key : {"\"status\":\"planned\"", "\"contact\":", "\"cost\":", "\"planning_ms\":",
                          "\"theta_interval\":[", "\"psi_interval\":["})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
  std::ifstream f(out);
  std::string header;
  std::getline(f, header);
  // The original nine columns, then (appended) what was planned, for pullbounds-simulate --plan.
  EXPECT_EQ(header, "i,d,phi,x,y,u_pred,l_pred,lower,upper,object,contact,class");
  int rows = 0;
  for (std::string l; std::getline(f, l);) ++rows;
  EXPECT_EQ(rows, 101);  // the start and N = 100 steps
}

TEST(PlanCli, NoPlanInsideTheWorkspaceIsAStatusWithExitThree) {
  const RunResult r = run(bin("pullbounds-plan") + " --table " + src("tables/acrylic.h5") +
                          " --start 0.25,0.25,0.3 --goal 0.5,0.35,1.2 --workspace 0.1,0.1 --radii 0.1");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("\"status\":\"no_plan_inside_workspace\""), std::string::npos) << r.out;
  const RunResult bad = run(bin("pullbounds-plan") + " --table " + src("tables/acrylic.h5") +
                            " --start 0.25,0.25 --goal 0.5,0.35,1.2");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--start x,y,psi"), std::string::npos) << bad.out;
}

TEST(PlanCli, PlannerRulesComeFromPlannerOptionsWithTheFlagNamed) {
  // The CLI only checks that a value is a number; the rule and its text are
  // PlannerOptions::validate's, reported under the flag that set the field.
  const std::string plan = bin("pullbounds-plan") + " --table " + src("tables/acrylic.h5") +
                           " --start 0.25,0.25,0.3 --goal 0.5,0.35,1.2";
  const std::pair<const char*, const char*> cases[] = {
      {" --d-max 5", "pullbounds-plan: error: --d-max: PlannerOptions::ddp.d_max = 5: must be in [1e-6, 1] m"},
      {" --steps 0", "pullbounds-plan: error: --steps: PlannerOptions::steps = 0: must be in 1..100000"},
      {" --lambda -1", "pullbounds-plan: error: --lambda: PlannerOptions::cost.lambda = -1: must be in [0, 1e9] 1/m^2"},
      {" --radii 0.1,200", "pullbounds-plan: error: --radii: PlannerOptions::turning_radii[1] = 200: must be in [1e-4, 100] m"},
  };
  for (const auto& [flags, line] : cases) {
    const RunResult r = run(plan + flags);
    EXPECT_EQ(r.code, 2) << flags << ": " << r.out;
    EXPECT_NE(r.out.find(line), std::string::npos) << flags << ": " << r.out;
  }
}

TEST(AllClis, VersionNamesTheVersionAndTheCommit) {
  for (const char* name : {"pullbounds-discretize", "pullbounds-sweep", "pullbounds-merge", "pullbounds-fit",
                           "pullbounds-verify", "pullbounds-diff", "pullbounds-query", "pullbounds-report",
                           "pullbounds-simulate", "pullbounds-plan", "pullbounds-experiment", "pullbounds-outer"}) {
    const RunResult r = run(bin(name) + " --version");
    EXPECT_EQ(r.code, 0) << name << ": " << r.out;
    EXPECT_EQ(r.out.rfind(std::string(name) + " " + pullbounds::version_string() + " (commit ", 0), 0u) << r.out;
    EXPECT_NE(r.out.find(pullbounds::git_commit()), std::string::npos) << r.out;
  }
}

// The shard checks a cluster run depends on (tools/slurm_merge.sh), without Slurm: the
// merge takes exactly shards 0..n-1 of one n-way run of the config, in any
// order, and refuses a missing, a duplicated or a foreign shard with one
// line naming it (exit 1), writing nothing.
TEST(MergeCli, RefusesMissingDuplicatedAndForeignShards) {
  const auto d = pullbounds::test::fresh_dir("merge_cli");
  const std::string tiny = (d / "tiny.yaml").string(), other = (d / "other.yaml").string();
  {
    std::ifstream in(src("configs/smoke.yaml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Two objects, 5 rho: a few seconds in all.
    text.replace(text.find("rho: {count: 17}"), 16, "rho: {count: 5}");
    text = text.substr(0, text.find("  - name: tripod"));
    std::ofstream(tiny) << text;
    std::ofstream(other) << text << "# another config\n";
  }
  const auto shard = [&](const std::string& cfg, int k, int n) {
    const std::string f = (d / (std::filesystem::path(cfg).stem().string() + "_" + std::to_string(k) + "of" +
                                std::to_string(n) + ".h5")).string();
    const RunResult r = run(bin("pullbounds-sweep") + " " + cfg + " --shard " + std::to_string(k) + "/" +
                            std::to_string(n) + " --threads 1 -o " + f);
    EXPECT_EQ(r.code, 0) << r.out;
    return f;
  };
  const std::string s0 = shard(tiny, 0, 3), s1 = shard(tiny, 1, 3), s2 = shard(tiny, 2, 3);
  const std::string half = shard(tiny, 1, 2), foreign = shard(other, 2, 3);
  const std::string out = (d / "merged.h5").string();
  const std::string merge = bin("pullbounds-merge") + " " + tiny + " ";
  // Any order is fine, and gives the single run's file.
  const RunResult ok = run(merge + s2 + " " + s0 + " " + s1 + " -o " + out);
  ASSERT_EQ(ok.code, 0) << ok.out;
  const std::string single = (d / "single.h5").string();
  ASSERT_EQ(run(bin("pullbounds-sweep") + " " + tiny + " --threads 2 -o " + single).code, 0);
  EXPECT_EQ(run("cmp " + out + " " + single).code, 0);
  std::filesystem::remove(out);

  struct Bad {
    std::string files, says;
  };
  const std::vector<Bad> bad{
      {s0 + " " + s2, "shard 1/3 is missing (have 2 of 3 files)"},
      {s0 + " " + s1 + " " + s1 + " " + s2, s1 + ": shard 1/3 again, also in " + s1},
      {s0 + " " + half + " " + s2, half + " is shard 1/2, but " + s0 + " is shard 0/3"},
      {s0 + " " + s1 + " " + foreign, foreign + ": config_sha256 differs from " + tiny},
  };
  for (const Bad& b : bad) {
    const RunResult r = run(merge + b.files + " -o " + out);
    EXPECT_EQ(r.code, 1) << b.files << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find(b.says), std::string::npos) << "expected '" << b.says << "' in: " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << b.files;
  }
}

// JSON output (RFC 8259): strings escape '"', '\' and every control
// character; numbers round-trip a double at 17 digits; non-finite is null.
TEST(JsonOutput, StringsAreEscapedAndNumbersRoundTrip) {
  using pullbounds::cli::json_number;
  using pullbounds::cli::json_string;
  EXPECT_EQ(json_string("plain"), "\"plain\"");
  EXPECT_EQ(json_string("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(json_string("back\\slash"), "\"back\\\\slash\"");
  EXPECT_EQ(json_string(std::string("tab\tnl\n\x01\0", 9)), "\"tab\\u0009nl\\u000a\\u0001\\u0000\"");
  EXPECT_EQ(json_string("ünï"), "\"ünï\"");  // UTF-8 passes through
  EXPECT_EQ(json_number(std::nan("")), "null");
  EXPECT_EQ(json_number(-INFINITY), "null");
  std::mt19937_64 rng(17);
  for (int i = 0; i < 10000; ++i) {
    double x;
    const uint64_t bits = rng();
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    EXPECT_EQ(std::strtod(json_number(x).c_str(), nullptr), x) << json_number(x);
  }
  EXPECT_EQ(json_number(0.1, 10), "0.1");
}

// pullbounds-fit keeps an existing table whose every number and embedded
// config equal the new one's (only its modification time moves, so make sees
// it current and a git checkout stays clean), and replaces one that differs.
TEST(FitCli, AnUnchangedTableIsKeptAndAChangedOneReplaced) {
  const auto d = temp_dir() / "fit_keep";
  std::filesystem::create_directories(d);
  const std::string body =
      "rho: {count: 9}\n"
      "classes: [exact]\n"
      "fit: {method: conservative, tolerance: 0.5, max_order: 4, check_factor: 2}\n"
      "objects:\n"
      "  - name: box\n"
      "    grid_spacing: 0.01\n"
      "    cop: {rule: centroid}\n"
      "    contacts: {rule: points, points: [[0.04, 0.0]]}\n"
      "    outline: {type: rectangle, width: 0.08, height: 0.06}\n";
  const auto write = [](const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p) << text;
  };
  const auto bytes = [](const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const std::string cfg = (d / "tiny.yaml").string(), sweep = (d / "tiny.sweep.h5").string(),
                    table = (d / "tiny.h5").string();
  write(cfg, "name: tiny\n" + body);
  const RunResult verbose = run(bin("pullbounds-sweep") + " " + cfg + " -o " + sweep + " --threads 1 --verbose");
  ASSERT_EQ(verbose.code, 0) << verbose.out;
  EXPECT_NE(verbose.out.find("pullbounds-sweep: box contact 0 exact: "), std::string::npos) << verbose.out;
  EXPECT_EQ(run(bin("pullbounds-sweep") + " " + cfg + " -o " + sweep + " --quiet --verbose").code, 2);
  ASSERT_EQ(run(bin("pullbounds-fit") + " " + cfg + " " + sweep + " -o " + table).code, 0);
  const std::string first = bytes(table);
  const auto past = std::filesystem::last_write_time(table) - std::chrono::hours(1);
  std::filesystem::last_write_time(table, past);

  const RunResult again = run(bin("pullbounds-fit") + " " + cfg + " " + sweep + " -o " + table);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("(unchanged:"), std::string::npos) << again.out;
  EXPECT_EQ(bytes(table), first);  // the very file, not a rewrite (a rewrite's git_commit could differ)
  EXPECT_GT(std::filesystem::last_write_time(table), past);

  // The same numbers under another config text: the table embeds its config, so it is replaced.
  write(cfg, "name: tiny\n# a comment changes the embedded config, not the numbers\n" + body);
  ASSERT_EQ(run(bin("pullbounds-sweep") + " " + cfg + " -o " + sweep + " --threads 1").code, 0);
  const RunResult changed = run(bin("pullbounds-fit") + " " + cfg + " " + sweep + " -o " + table);
  ASSERT_EQ(changed.code, 0) << changed.out;
  EXPECT_EQ(changed.out.find("(unchanged:"), std::string::npos) << changed.out;
  EXPECT_NE(bytes(table), first);  // same binaries, same numbers: only the embedded config differs
  std::filesystem::remove_all(d);
}

// A contact by point has its own flag in polygon mode (--contact x,y stays
// accepted there); by index, --contact K, in config mode; mixing is refused.
TEST(QueryCli, ContactPointAndContactIndexAreDistinctFlags) {
  const std::string poly = bin("pullbounds-query") + " --polygon \"0,0 0.08,0 0.08,0.05 0,0.05\" --rho 0.5 --class exact";
  const RunResult a = run(poly + " --contact-point 0.08,0.025");
  const RunResult b = run(poly + " --contact 0.08,0.025");
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  const auto strip_time = [](const std::string& s) { return s.substr(0, s.find("\"seconds\"")); };
  EXPECT_EQ(strip_time(a.out), strip_time(b.out));
  EXPECT_EQ(run(poly + " --contact-point 0.08,0.025 --contact 0.08,0.025").code, 2);
  EXPECT_EQ(run(bin("pullbounds-query") + " --config " + src("configs/smoke.yaml") +
                " --object square --contact-point 0,0 --rho 0.5 --class exact").code, 2);
}
