#include "config/config.h"
#include "geometry/discretize.h"
#include "model/object_model.h"
#include "mechanics/bound_class.h"
#include "mechanics/support_set.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace pc = pullbounds::config;

namespace {
std::string source(const std::string& rel) { return std::string(PULLBOUNDS_SOURCE_DIR) + "/" + rel; }

const char* kGood = R"(name: t
rho: {count: 5}
classes: [exact, "fraction:0.5", peshkin]
defaults:
  grid_spacing: 0.01
  cop: {rule: centroid}
  contacts: {rule: arc_length, count: 4}
objects:
  - name: sq
    outline: {type: rectangle, width: 0.09, height: 0.09}
)";

// Replaces the first occurrence of `from` in kGood.
std::string good_with(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

std::string error_of(const std::string& text, const std::string& path = "mem.yaml") {
  try {
    pc::parse_config(text, path);
  } catch (const pc::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Config, EveryShippedConfigValidates) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source("configs"))) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const pc::Config cfg = pc::load_config(entry.path().string());
    EXPECT_FALSE(cfg.objects.empty());
    for (const auto& o : cfg.objects) EXPECT_EQ(o.contacts.size(), o.cops.size());
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(Config, MitFollowsTheProtocol) {
  const pc::Config cfg = pc::load_config(source("configs/mit.yaml"));
  ASSERT_EQ(cfg.objects.size(), 11u);
  EXPECT_EQ(cfg.rho.size(), 201u);
  EXPECT_DOUBLE_EQ(cfg.rho.front(), -M_PI);
  EXPECT_DOUBLE_EQ(cfg.rho.back(), M_PI);
  ASSERT_EQ(cfg.classes.size(), 3u);
  for (const auto& o : cfg.objects) {
    EXPECT_EQ(o.contacts.size(), 10u) << o.name;
    EXPECT_DOUBLE_EQ(o.grid_spacing, 0.004);
    EXPECT_EQ(o.peshkin.vertices, 100);
    // press-pull: CoP = 2/3 centroid + 1/3 contact
    const auto c = pullbounds::geometry::area_centroid(o.outline);
    for (size_t k = 0; k < o.contacts.size(); ++k)
      EXPECT_NEAR((o.cops[k] - (2.0 / 3.0 * c + 1.0 / 3.0 * o.contacts[k])).norm(), 0, 1e-15);
  }
  const auto* butter = cfg.find_object("butter");
  ASSERT_NE(butter, nullptr);
  EXPECT_EQ(butter->outline[0].vertices.size(), 636u);  // 637 rows, last repeats first
  EXPECT_NEAR(pullbounds::geometry::area(butter->outline), 0.0115974, 1e-6);
}

TEST(Config, UnknownKeySuggestsTheNearest) {
  const std::string e = error_of(good_with("grid_spacing: 0.01", "grid_spacng: 0.01"));
  EXPECT_EQ(e, "mem.yaml:5: defaults.grid_spacng = 0.01: unknown key (did you mean 'grid_spacing'?)");
}

TEST(Config, NonPositiveSpacingNamesLineAndKey) {
  EXPECT_EQ(error_of(good_with("grid_spacing: 0.01", "grid_spacing: -0.004")),
            "mem.yaml:5: defaults.grid_spacing = -0.004: must be > 0");
}

TEST(Config, RejectsNaNAndInf) {
  EXPECT_NE(error_of(good_with("width: 0.09", "width: .nan")).find("objects[0].outline.width = .nan: must be a finite number"),
            std::string::npos);
  EXPECT_NE(error_of(good_with("width: 0.09", "width: .inf")).find("must be a finite number"), std::string::npos);
}

TEST(Config, RejectsFractionOutsideUnitInterval) {
  EXPECT_NE(error_of(good_with("\"fraction:0.5\"", "\"fraction:1.5\"")).find("classes[1] = fraction:1.5: 'fraction:1.5': fraction must lie in (0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of(good_with("\"fraction:0.5\"", "\"fraction:0\"")).find("must lie in (0, 1]"), std::string::npos);
}

TEST(Config, RejectsFractionWithTooFewPoints) {
  const std::string e = error_of(good_with("\"fraction:0.5\"", "\"fraction:0.0001\""));
  EXPECT_NE(e.find("classes[1] = fraction:0.0001: fraction 1e-04 x 117 support points < 1"), std::string::npos) << e;
}

TEST(Config, RejectsCopOutsideHull) {
  const std::string e = error_of(good_with("cop: {rule: centroid}", "cop: {rule: point, point: [0.2, 0.0]}"));
  EXPECT_NE(e.find("mem.yaml:6: defaults.cop = {...}: CoP lies outside the support's convex hull"), std::string::npos) << e;
}

TEST(Config, RejectsNonSimplePolygon) {
  const std::string e = error_of(good_with("{type: rectangle, width: 0.09, height: 0.09}",
                                           "{type: polygon, vertices: [[0,0],[0.1,0.1],[0.1,0],[0,0.1]]}"));
  EXPECT_NE(e.find("objects[0].outline.vertices = [...]: polygon is not simple"), std::string::npos) << e;
}

TEST(Config, RejectsMissingCsv) {
  const std::string e = error_of(good_with("{type: rectangle, width: 0.09, height: 0.09}",
                                           "{type: csv, file: nowhere.csv}"),
                                 "/tmp/x/mem.yaml");
  EXPECT_NE(e.find("/tmp/x/mem.yaml:10: objects[0].outline.file = nowhere.csv: cannot open CSV file /tmp/x/nowhere.csv"),
            std::string::npos)
      << e;
}

TEST(Config, RejectsBadRhoAndClasses) {
  EXPECT_NE(error_of(good_with("rho: {count: 5}", "rho: {count: 1}")).find("rho.count = 1: must lie in [2"), std::string::npos);
  EXPECT_NE(error_of(good_with("rho: {count: 5}", "rho: {values: [0.1, 0.0]}")).find("values must increase strictly"),
            std::string::npos);
  EXPECT_NE(error_of(good_with("peshkin]", "peshkn]")).find("class must be exact, fraction:F or peshkin"), std::string::npos);
}

TEST(Config, FitDominateIsReadAndChecked) {
  const auto with = [](const std::string& fit) { return good_with("rho: {count: 5}", "rho: {count: 5}\nfit: " + fit); };
  EXPECT_EQ(pc::parse_config(kGood, "mem.yaml").fit.dominate, pullbounds::fit::Dominates::InnerCells);  // the default
  EXPECT_EQ(pc::parse_config(with("{dominate: outer}"), "mem.yaml").fit.dominate, pullbounds::fit::Dominates::Outer);
  EXPECT_EQ(pc::parse_config(with("{dominate: inner_cells}"), "mem.yaml").fit.dominate,
            pullbounds::fit::Dominates::InnerCells);
  const std::string e = error_of(with("{dominate: inner}"));
  EXPECT_EQ(e.rfind("mem.yaml:3: fit.dominate", 0), 0u) << e;
  EXPECT_NE(e.find("must be inner_cells or outer"), std::string::npos) << e;
  EXPECT_NE(error_of(with("{dominate: [outer]}")).find("fit.dominate"), std::string::npos);
}

TEST(Config, FitEquilibriumWeightIsReadAndRangeChecked) {
  const auto with = [](const std::string& fit) { return good_with("rho: {count: 5}", "rho: {count: 5}\nfit: " + fit); };
  EXPECT_EQ(error_of(with("{equilibrium_weight: -0.1}")),
            "mem.yaml:3: fit.equilibrium_weight = -0.1: must be in [0, 100]");
  EXPECT_NE(error_of(with("{equilibrium_weight: .nan}")).find("must be a finite number"), std::string::npos);
  EXPECT_EQ(pc::parse_config(with("{equilibrium_weight: 2.5}"), "mem.yaml").fit.equilibrium_weight, 2.5);
  EXPECT_EQ(pc::parse_config(kGood, "mem.yaml").fit.equilibrium_weight, 0.1);  // the default
  // The solver's tolerance rule is FastOptions', reported at its key.
  EXPECT_EQ(error_of(good_with("rho: {count: 5}", "rho: {count: 5}\nsolver: {tolerance: 5}")),
            "mem.yaml:3: solver.tolerance = 5: must be in [1e-14, 1] rad/m");
}

TEST(Config, SolverHalfTurnIsABooleanAndOnByDefault) {
  const auto with = [](const std::string& solver) {
    return good_with("rho: {count: 5}", "rho: {count: 5}\nsolver: " + solver);
  };
  EXPECT_TRUE(pc::parse_config(kGood, "mem.yaml").solver.half_turn);
  EXPECT_FALSE(pc::parse_config(with("{half_turn: false}"), "mem.yaml").solver.half_turn);
  EXPECT_TRUE(pc::parse_config(with("{half_turn: true}"), "mem.yaml").solver.half_turn);
  EXPECT_EQ(error_of(with("{half_turn: 1}")), "mem.yaml:3: solver.half_turn = 1: must be true or false");
}

TEST(Config, RejectsDuplicateNamesAndBadContacts) {
  std::string twice = std::string(kGood) + "  - name: sq\n    outline: {type: rectangle, width: 0.05, height: 0.05}\n";
  EXPECT_NE(error_of(twice).find("is used twice"), std::string::npos);
  EXPECT_NE(error_of(good_with("{rule: arc_length, count: 4}", "{rule: points, points: [[0.3, 0]]}"))
                .find("contact lies outside the object"),
            std::string::npos);
  EXPECT_NE(error_of(good_with("{rule: arc_length, count: 4}", "{rule: foot, foot: 0}"))
                .find("foot contacts need an npod outline"),
            std::string::npos);
}

TEST(Config, YamlSyntaxErrorHasALine) {
  const std::string e = error_of("name: [unclosed\n");
  EXPECT_EQ(e.rfind("mem.yaml:", 0), 0u) << e;
}

TEST(Config, NpodFamilyExpandsDeterministically) {
  const std::string text = good_with("  - name: sq\n    outline: {type: rectangle, width: 0.09, height: 0.09}\n",
                                     "  - name: pod\n    count: 3\n    outline: {type: npod, feet: 3, seed: 4}\n"
                                     "    contacts: {rule: foot, foot: random}\n");
  const pc::Config a = pc::parse_config(text, "mem.yaml"), b = pc::parse_config(text, "mem.yaml");
  ASSERT_EQ(a.objects.size(), 3u);
  EXPECT_EQ(a.objects[2].name, "pod_02");
  EXPECT_EQ(a.objects[1].contacts[0], b.objects[1].contacts[0]);
  EXPECT_NE(a.objects[0].outline[0].vertices[0], a.objects[1].outline[0].vertices[0]);
}

TEST(Config, StrictnessDuplicateKeysSecondDocumentsAndNames) {
  // yaml-cpp keeps a duplicate key and lookups find the first: the second
  // was silently ignored. Refused, with the line of the second.
  const std::string dup = error_of(good_with("rho: {count: 5}", "rho: {count: 5}\nrho: {count: 9}"));
  EXPECT_EQ(dup.rfind("mem.yaml:3: rho", 0), 0u) << dup;
  EXPECT_NE(dup.find("key given twice"), std::string::npos) << dup;
  const std::string nested = error_of(good_with("{rule: centroid}", "{rule: centroid, rule: point}"));
  EXPECT_NE(nested.find("defaults.cop.rule"), std::string::npos) << nested;
  // A second YAML document would be ignored: refused.
  const std::string two = error_of(std::string(kGood) + "---\nname: other\n");
  EXPECT_NE(two.find("one YAML document"), std::string::npos) << two;
  // Empty names and names with a NUL.
  EXPECT_NE(error_of(good_with("- name: sq", "- name: ''")).find("non-empty word"), std::string::npos);
  EXPECT_NE(error_of(good_with("name: t", "name: ''")).find("non-empty word"), std::string::npos);
  const std::string nul = error_of(good_with("- name: sq", "- name: \"s\\0q\""));
  EXPECT_NE(nul.find("non-empty word"), std::string::npos) << nul;
}

TEST(Config, ReadingIsBounded) {
  // A device (/dev/zero) or a huge file is refused after at most
  // kMaxConfigBytes, not read into memory to the end.
  try {
    pc::load_config("/dev/zero");
    FAIL() << "/dev/zero was taken as a config";
  } catch (const pc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 16 MiB"), std::string::npos) << e.what();
  }
  const auto path = std::filesystem::temp_directory_path() / ("pullbounds_nul_" + std::to_string(::getpid()));
  std::ofstream(path) << std::string(kGood) << std::string(1, '\0');
  try {
    pc::load_config(path.string());
    FAIL() << "a config with a NUL byte was taken";
  } catch (const pc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("NUL"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(Config, OneClassRuleForEveryEntryPoint) {
  // f N >= 1 and f in (0, 1], the same sentence from the config, from
  // make_support_set (the CLI, the online API, Python, simulate) and from
  // class_rule_violation itself.
  namespace pm = pullbounds::mechanics;
  EXPECT_TRUE(pm::class_rule_violation({pm::ClassKind::Fraction, 0.5}, 10).empty());
  EXPECT_TRUE(pm::class_rule_violation({pm::ClassKind::Fraction, 0.1}, 10).empty());  // f N = 1 exactly
  EXPECT_FALSE(pm::class_rule_violation({pm::ClassKind::Fraction, 0.09}, 10).empty());
  EXPECT_FALSE(pm::class_rule_violation({pm::ClassKind::Fraction, 1e-20}, 600).empty());
  EXPECT_FALSE(pm::class_rule_violation({pm::ClassKind::Fraction, 0.0}, 600).empty());
  EXPECT_TRUE(pm::class_rule_violation({pm::ClassKind::Exact, 1.0}, 1).empty());
  const std::vector<pullbounds::geometry::Vec2> support{{0, 0}, {1, 0}, {0, 1}};
  const pullbounds::geometry::Region region{pullbounds::geometry::Polygon{{{0, 0}, {1, 0}, {0, 1}}}};
  try {
    pm::make_support_set(support, region, {0, 0}, {0.3, 0.3}, {pm::ClassKind::Fraction, 0.2}, {});
    FAIL() << "f N = 0.6 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "class fraction:0.2: " + pm::class_rule_violation({pm::ClassKind::Fraction, 0.2}, 3));
  }
  const std::string cfg = error_of(good_with("\"fraction:0.5\"", "\"fraction:0.001\""));
  EXPECT_NE(cfg.find("no distribution of the class exists (f N >= 1 is needed) for object 'sq'"), std::string::npos)
      << cfg;
}

// First-day forms: `cop: centroid` as the CLI and Python spell it, and hints
// that name the expected form where a config gives a bare list or looks like
// millimetres.
TEST(Config, FirstDayFormsAndHints) {
  const auto a = pc::parse_config(good_with("cop: {rule: centroid}", "cop: centroid"), "mem.yaml");
  const auto b = pc::parse_config(kGood, "mem.yaml");
  ASSERT_EQ(a.objects.size(), 1u);
  EXPECT_EQ(a.objects[0].cop_rule, b.objects[0].cop_rule);
  EXPECT_EQ(a.objects[0].cops, b.objects[0].cops);
  EXPECT_NE(error_of(good_with("cop: {rule: centroid}", "cop: middle")).find("{rule: point, point: [x, y]}"),
            std::string::npos);
  const std::string contacts = error_of(good_with("contacts: {rule: arc_length, count: 4}", "contacts: [[0.045, 0]]"));
  EXPECT_NE(contacts.find("mem.yaml:"), std::string::npos) << contacts;
  EXPECT_NE(contacts.find("{rule: points, points: [[x, y], ...]}"), std::string::npos) << contacts;
  const std::string outline = error_of(good_with("outline: {type: rectangle, width: 0.09, height: 0.09}",
                                                 "outline: [[0, 0], [0.09, 0], [0.09, 0.09]]"));
  EXPECT_NE(outline.find("{type: polygon, vertices: [[x, y], ...]}"), std::string::npos) << outline;
  // A 90 mm square written in millimetres is 90 m across.
  const std::string mm = error_of(good_with("width: 0.09, height: 0.09", "width: 90, height: 90"));
  EXPECT_NE(mm.find("millimetres"), std::string::npos) << mm;
}

// The reader's support points are reused by the model only while the spec
// still has the outline and grid spacing they were computed for: a spec made
// coarser after reading is discretised again (a stale cache would silently
// solve the finer grid).
TEST(Config, TheReadersSupportIsReusedOnlyForTheSameGrid) {
  const auto cfg = pc::parse_config(kGood, "mem.yaml");
  pc::ObjectSpec spec = cfg.objects.at(0);
  const auto as_read = pullbounds::model::build_model(spec);
  EXPECT_EQ(as_read.support.size(), pullbounds::geometry::discretize_support(spec.outline, spec.grid_spacing).size());
  spec.grid_spacing *= 2.0;
  const auto coarser = pullbounds::model::build_model(spec);
  EXPECT_EQ(coarser.support.size(), pullbounds::geometry::discretize_support(spec.outline, spec.grid_spacing).size());
  EXPECT_LT(coarser.support.size(), as_read.support.size());
  spec.grid_spacing /= 2.0;
  spec.outline[0].vertices[0] *= 0.9;  // another outline, the same spacing
  const auto moved = pullbounds::model::build_model(spec);
  EXPECT_EQ(moved.support, pullbounds::geometry::discretize_support(spec.outline, spec.grid_spacing));
}
