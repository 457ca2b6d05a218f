#include "config/config.h"
#include "pullbounds/angles.h"

#include "config/yaml_reader.h"
#include "geometry/cop_rules.h"
#include "geometry/discretize.h"
#include "geometry/npod.h"
#include "geometry/limits.h"
#include "geometry/polygon_validity.h"
#include "geometry/random.h"
#include "geometry/shapes.h"
#include "mechanics/near_contact.h"
#include "solve/fast_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace pullbounds::config {
namespace {

namespace fs = std::filesystem;
using YAML::Node;

using geometry::limits::kGeometrySlack;
using geometry::limits::kMaxCoordinate;
using geometry::limits::kMaxGridSpacing;
using geometry::limits::kMaxSupportPoints;
using geometry::limits::kMinGridSpacing;
constexpr long kMaxCount = 10000;
// A whole config: the sweep keeps every (task, dense rho) result in memory
// (~100 bytes each with its cells), and the models every support point.
constexpr double kMaxTaskRho = 1e7;
constexpr long kMaxContacts = 1000;  // per object
constexpr double kMaxTotalSupportPoints = 5e6;
constexpr int kDefaultEllipseVertices = 100;

std::string idx(const std::string& base, size_t i) { return base + "[" + std::to_string(i) + "]"; }

struct Ctx {
  YamlReader r;
  fs::path base_dir;
};

// The node for `key` in the object, else in defaults; `path` says which it was.
Node pick(const Node& object, const Node& defaults, const std::string& key,
          const std::string& object_path, std::string& path) {
  if (object[key]) {
    path = object_path + "." + key;
    return object[key];
  }
  path = "defaults." + key;
  if (defaults.IsDefined() && defaults.IsMap() && defaults[key]) return defaults[key];
  return Node(YAML::NodeType::Undefined);
}

geometry::Polygon checked_polygon(const Ctx& c, const Node& node, const std::string& path,
                                  geometry::Polygon p) {
  const std::string broken = geometry::polygon_rule_violation(p);
  if (!broken.empty()) c.r.fail(node, path, broken);
  return geometry::counter_clockwise(std::move(p));
}

geometry::Polygon read_csv_outline(const Ctx& c, const Node& node, const std::string& path) {
  const std::string file = c.r.string(node, path);
  const fs::path full = fs::path(file).is_absolute() ? fs::path(file) : c.base_dir / file;
  std::ifstream in(full);
  if (!in) c.r.fail(node, path, "cannot open CSV file " + full.string());
  geometry::Polygon p;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (lineno == 1 && line.find_first_of("0123456789") != 0 && line[0] != '-' && line[0] != '.') continue;  // header
    double x = NAN, y = NAN;
    char comma = 0;
    std::istringstream ls(line);
    if (!(ls >> x >> comma >> y) || comma != ',' || !std::isfinite(x) || !std::isfinite(y))
      c.r.fail(node, path, full.string() + ":" + std::to_string(lineno) + ": expected 'x,y' in metres");
    p.vertices.emplace_back(x, y);
  }
  if (p.vertices.size() >= 2 && p.vertices.front() == p.vertices.back()) p.vertices.pop_back();
  return p;
}

struct OutlineResult {
  std::string type;
  std::vector<Region> regions;                 // one per instance (count > 1 only for npods)
  std::vector<std::vector<Vec2>> foot_centres; // npods
  std::vector<uint64_t> seeds;
};

OutlineResult read_outline(const Ctx& c, const Node& node, const std::string& path, long count) {
  if (node.IsDefined() && !node.IsMap())
    c.r.fail(node, path, "expected a mapping: {type: polygon, vertices: [[x, y], ...]} (metres), or type csv, "
                         "rectangle, ellipse, regular_polygon, npod (configs/README.md)");
  c.r.require_map(node, path);
  OutlineResult out;
  out.type = c.r.string(node["type"], path + ".type");
  const std::string& t = out.type;
  auto centre_of = [&](const Node& n) {
    return n["centre"] ? c.r.point(n["centre"], path + ".centre") : Vec2(Vec2::Zero());
  };
  if (t != "npod" && count != 1) c.r.fail(node, path + ".type", "count > 1 is only for npod outlines");
  if (t == "polygon") {
    c.r.check_keys(node, path, {"type", "vertices"});
    geometry::Polygon p{c.r.points(node["vertices"], path + ".vertices")};
    out.regions.push_back({checked_polygon(c, node["vertices"], path + ".vertices", p)});
  } else if (t == "csv") {
    c.r.check_keys(node, path, {"type", "file"});
    out.regions.push_back({checked_polygon(c, node["file"], path + ".file",
                                           read_csv_outline(c, node["file"], path + ".file"))});
  } else if (t == "rectangle") {
    c.r.check_keys(node, path, {"type", "width", "height", "centre"});
    out.regions.push_back({geometry::rectangle(c.r.positive(node["width"], path + ".width"),
                                               c.r.positive(node["height"], path + ".height"),
                                               centre_of(node))});
  } else if (t == "ellipse") {
    c.r.check_keys(node, path, {"type", "a", "b", "vertices", "centre", "angle"});
    const int v = node["vertices"] ? static_cast<int>(c.r.integer(node["vertices"], path + ".vertices", 8, 100000))
                                   : kDefaultEllipseVertices;
    const double angle = node["angle"] ? c.r.number(node["angle"], path + ".angle") : 0.0;
    out.regions.push_back({geometry::ellipse(c.r.positive(node["a"], path + ".a"),
                                             c.r.positive(node["b"], path + ".b"), v,
                                             centre_of(node), angle)});
  } else if (t == "regular_polygon") {
    c.r.check_keys(node, path, {"type", "sides", "circumradius", "start_angle", "centre"});
    const int sides = static_cast<int>(c.r.integer(node["sides"], path + ".sides", 3, 100000));
    const double start = node["start_angle"] ? c.r.number(node["start_angle"], path + ".start_angle") : 0.0;
    out.regions.push_back({geometry::regular_polygon(
        sides, c.r.positive(node["circumradius"], path + ".circumradius"), centre_of(node), start)});
  } else if (t == "npod") {
    c.r.check_keys(node, path, {"type", "feet", "radius", "area_fraction", "area_jitter", "max_aspect",
                                "foot_vertices", "seed"});
    geometry::NpodOptions o;
    o.feet = static_cast<int>(c.r.integer(node["feet"], path + ".feet", 1, 64));
    if (node["radius"]) o.radius = c.r.positive(node["radius"], path + ".radius");
    if (node["area_fraction"]) o.area_fraction = c.r.positive(node["area_fraction"], path + ".area_fraction");
    if (node["area_jitter"]) o.area_jitter = c.r.number(node["area_jitter"], path + ".area_jitter");
    if (node["max_aspect"]) o.max_aspect = c.r.number(node["max_aspect"], path + ".max_aspect");
    if (node["foot_vertices"])
      o.foot_vertices = static_cast<int>(c.r.integer(node["foot_vertices"], path + ".foot_vertices", 8, 10000));
    if (o.area_jitter < 0 || o.area_jitter >= o.area_fraction)
      c.r.fail(node["area_jitter"], path + ".area_jitter", "must lie in [0, area_fraction)");
    if (o.area_fraction + o.area_jitter >= 1.0)
      c.r.fail(node["area_fraction"], path + ".area_fraction", "area_fraction + area_jitter must be < 1");
    if (o.max_aspect < 1.0) c.r.fail(node["max_aspect"], path + ".max_aspect", "must be >= 1");
    const uint64_t seed = static_cast<uint64_t>(c.r.integer(node["seed"], path + ".seed", 0, (1L << 53)));
    for (long k = 0; k < count; ++k) {
      const uint64_t s = geometry::derive_seed(seed, static_cast<uint64_t>(k));
      try {
        geometry::Npod pod = geometry::generate_npod(o, s);
        out.regions.push_back(pod.feet);
        out.foot_centres.push_back(pod.foot_centres);
        out.seeds.push_back(s);
      } catch (const std::runtime_error& e) {
        c.r.fail(node, path, e.what());
      }
    }
  } else {
    c.r.fail(node["type"], path + ".type",
             "must be one of polygon, csv, rectangle, ellipse, regular_polygon, npod");
  }
  return out;
}

// The Options structs state their own rules (validate(): "Type::field =
// value: rule"); a config reports the first one broken at the YAML key that
// set the field (`section.field`, its line), with the same rule text.
void fail_on_first_rule(const Ctx& c, const Node& section, const std::string& name,
                        const std::vector<std::string>& broken) {
  if (broken.empty()) return;
  const std::string& b = broken.front();
  const size_t colons = b.find("::"), eq = b.find(" = "), rule = b.find(": ", eq == std::string::npos ? 0 : eq);
  if (colons == std::string::npos || eq == std::string::npos || rule == std::string::npos)
    throw std::logic_error("unexpected rule format: " + b);
  const std::string field = b.substr(colons + 2, eq - colons - 2);
  const Node key = section[field];
  c.r.fail(key ? key : section, name + "." + field, b.substr(rule + 2));
}

std::vector<Vec2> read_contacts(const Ctx& c, const Node& node, const std::string& path,
                                const Region& outline, const std::vector<Vec2>* feet,
                                uint64_t instance_seed) {
  if (!node.IsDefined()) c.r.fail(node, path, "required: contacts (rule: points, arc_length or foot)");
  if (!node.IsMap())
    c.r.fail(node, path, "expected a mapping: {rule: points, points: [[x, y], ...]}, {rule: arc_length, count: N} "
                         "or {rule: foot, foot: K|random|all}");
  const std::string rule = c.r.string(node["rule"], path + ".rule");
  std::vector<Vec2> out;
  if (rule == "points") {
    c.r.check_keys(node, path, {"rule", "points"});
    out = c.r.points(node["points"], path + ".points");
    if (out.empty()) c.r.fail(node["points"], path + ".points", "needs at least one point");
    if (out.size() > static_cast<size_t>(kMaxContacts)) c.r.fail(node["points"], path + ".points", "at most 1000 contacts per object");
    for (size_t i = 0; i < out.size(); ++i)
      if (!geometry::on_or_inside(outline, out[i], kGeometrySlack))
        c.r.fail(node["points"][i], idx(path + ".points", i), "contact lies outside the object");
  } else if (rule == "arc_length") {
    c.r.check_keys(node, path, {"rule", "count"});
    const long n = c.r.integer(node["count"], path + ".count", 1, kMaxContacts);
    if (outline.size() != 1) c.r.fail(node, path + ".rule", "arc_length needs an object with one outline");
    const double L = geometry::perimeter(outline[0]);
    for (long k = 1; k <= n; ++k) out.push_back(geometry::point_at_arc_length(outline[0], k * L / n));
  } else if (rule == "foot") {
    c.r.check_keys(node, path, {"rule", "foot"});
    if (!feet) c.r.fail(node, path + ".rule", "foot contacts need an npod outline");
    const Node f = node["foot"];
    if (f.IsDefined() && f.IsScalar() && f.Scalar() == "random") {
      geometry::Random rng(geometry::derive_seed(instance_seed, 0xF007));
      out.push_back((*feet)[static_cast<size_t>(rng.index(static_cast<int>(feet->size())))]);
    } else if (f.IsDefined() && f.IsScalar() && f.Scalar() == "all") {
      out = *feet;
    } else {
      const long k = c.r.integer(f, path + ".foot", 0, static_cast<long>(feet->size()) - 1);
      out.push_back((*feet)[static_cast<size_t>(k)]);
    }
  } else {
    c.r.fail(node["rule"], path + ".rule", "must be one of points, arc_length, foot");
  }
  return out;
}

void read_cop(const Ctx& c, const Node& node, const std::string& path, ObjectSpec& obj) {
  const Vec2 centroid = geometry::area_centroid(obj.outline);
  Vec2 point = centroid;
  if (!node.IsDefined() || (node.IsScalar() && node.Scalar() == "centroid")) {
    obj.cop_rule = CopRule::Centroid;  // `cop: centroid`, as the CLI and Python spell it
  } else {
    if (!node.IsMap())
      c.r.fail(node, path, "expected centroid or a mapping: {rule: centroid}, {rule: point, point: [x, y]} or "
                           "{rule: press_pull, weight: w}");
    const std::string rule = c.r.string(node["rule"], path + ".rule");
    if (rule == "centroid") {
      c.r.check_keys(node, path, {"rule"});
      obj.cop_rule = CopRule::Centroid;
    } else if (rule == "point") {
      c.r.check_keys(node, path, {"rule", "point"});
      obj.cop_rule = CopRule::Point;
      point = c.r.point(node["point"], path + ".point");
    } else if (rule == "press_pull") {
      c.r.check_keys(node, path, {"rule", "weight"});
      obj.cop_rule = CopRule::PressPull;
      obj.press_pull_weight = c.r.number(node["weight"], path + ".weight");
      if (!geometry::press_pull_weight_ok(obj.press_pull_weight))
        c.r.fail(node["weight"], path + ".weight", geometry::kPressPullWeightRule);
    } else {
      c.r.fail(node["rule"], path + ".rule", "must be one of centroid, point, press_pull");
    }
  }
  std::vector<Vec2> hull_pts;
  for (const auto& p : obj.outline) hull_pts.insert(hull_pts.end(), p.vertices.begin(), p.vertices.end());
  const auto hull = geometry::convex_hull(hull_pts);
  obj.cops.clear();
  for (size_t k = 0; k < obj.contacts.size(); ++k) {
    const Vec2 cop = obj.cop_rule == CopRule::PressPull
                         ? geometry::press_pull_cop(centroid, obj.contacts[k], obj.press_pull_weight)
                         : point;
    if (const std::string broken = geometry::cop_rule_violation(hull, cop, obj.contacts[k]); !broken.empty())
      c.r.fail(node, path, "CoP " + broken + ", at contact " + std::to_string(k));
    obj.cops.push_back(cop);
  }
}

mechanics::PeshkinDisc read_peshkin(const Ctx& c, const Node& node, const std::string& path) {
  mechanics::PeshkinDisc d;
  if (!node.IsDefined()) return d;
  c.r.check_keys(node, path, {"disc_vertices", "grid_spacing"});
  if (node["disc_vertices"])
    d.vertices = static_cast<int>(c.r.integer(node["disc_vertices"], path + ".disc_vertices", 8, 100000));
  if (node["grid_spacing"]) {
    d.grid_spacing = c.r.positive(node["grid_spacing"], path + ".grid_spacing");
    if (!(d.grid_spacing >= kMinGridSpacing && d.grid_spacing <= kMaxGridSpacing))
      c.r.fail(node["grid_spacing"], path + ".grid_spacing", "must be in [1e-05, 10] m");
  }
  return d;
}

std::vector<double> read_rho(const Ctx& c, const Node& node) {
  if (!node.IsDefined()) c.r.fail(node, "rho", "required: rho: {count: N} or rho: {values: [...]}");
  c.r.check_keys(node, "rho", {"count", "values"});
  std::vector<double> rho;
  if (node["count"] && node["values"]) c.r.fail(node, "rho", "give count or values, not both");
  if (node["count"]) {
    const long n = c.r.integer(node["count"], "rho.count", 2, 1000000);
    for (long i = 0; i < n; ++i) rho.push_back(-kPi + 2.0 * kPi * static_cast<double>(i) / (n - 1));
    rho.back() = kPi;
  } else if (node["values"]) {
    c.r.require_sequence(node["values"], "rho.values");
    for (size_t i = 0; i < node["values"].size(); ++i) {
      const double v = c.r.number(node["values"][i], idx("rho.values", i));
      if (v < -kPi || v > kPi) c.r.fail(node["values"][i], idx("rho.values", i), "must lie in [-pi, pi]");
      if (!rho.empty() && v <= rho.back())
        c.r.fail(node["values"][i], idx("rho.values", i), "values must increase strictly");
      rho.push_back(v);
    }
    if (rho.empty()) c.r.fail(node["values"], "rho.values", "needs at least one value");
  } else {
    c.r.fail(node, "rho", "give count or values");
  }
  return rho;
}

// `classes`: a non-empty list of distinct class spellings (mechanics/bound_class.h).
std::vector<mechanics::BoundClass> read_classes(Ctx& c, const Node& classes) {
  std::vector<mechanics::BoundClass> out;
  if (!classes.IsDefined()) c.r.fail(classes, "classes", "required: a list such as [exact, fraction:0.5, peshkin]");
  c.r.require_sequence(classes, "classes");
  for (size_t i = 0; i < classes.size(); ++i) {
    try {
      const auto bc = mechanics::parse_bound_class(c.r.string(classes[i], idx("classes", i)));
      for (const auto& prev : out)
        if (prev == bc) c.r.fail(classes[i], idx("classes", i), "class listed twice");
      out.push_back(bc);
    } catch (const std::invalid_argument& e) {
      c.r.fail(classes[i], idx("classes", i), e.what());
    }
  }
  if (out.empty()) c.r.fail(classes, "classes", "needs at least one class");
  return out;
}

// A named choice (`node` at `key_path`) through its parser: the parser's
// std::invalid_argument becomes the reader's error at that key.
template <class Parse>
auto parse_choice(const Ctx& c, const Node& node, const std::string& key_path, Parse parse) {
  try {
    return parse(c.r.string(node, key_path));
  } catch (const std::invalid_argument& e) {
    c.r.fail(node, key_path, e.what());
  }
}

// `solver:` (method, tolerance, half_turn), validated as FastOptions validates them.
void read_solver(Ctx& c, const Node& s, SolverOptions& solver) {
  c.r.check_keys(s, "solver", {"method", "tolerance", "half_turn"});
  if (s["method"]) solver.method = parse_choice(c, s["method"], "solver.method", solve::parse_solver_method);
  if (s["tolerance"]) solver.tolerance = c.r.positive(s["tolerance"], "solver.tolerance");
  if (s["half_turn"]) solver.half_turn = c.r.boolean(s["half_turn"], "solver.half_turn");
  solve::FastOptions fast;
  fast.tolerance = solver.tolerance;
  fail_on_first_rule(c, s, "solver", fast.validate());
}

// `fit:`, validated as FitOptions validates them.
void read_fit(Ctx& c, const Node& f, FitOptions& opt) {
  c.r.check_keys(f, "fit",
                 {"method", "tolerance", "min_order", "max_order", "check_factor", "equilibrium_weight", "dominate"});
  if (f["method"]) opt.method = parse_choice(c, f["method"], "fit.method", parse_fit_method);
  if (f["dominate"]) opt.dominate = parse_choice(c, f["dominate"], "fit.dominate", fit::parse_dominates);
  if (f["tolerance"]) opt.tolerance = c.r.positive(f["tolerance"], "fit.tolerance");
  if (f["min_order"]) opt.min_order = static_cast<int>(c.r.integer(f["min_order"], "fit.min_order", 0, 200));
  if (f["max_order"]) opt.max_order = static_cast<int>(c.r.integer(f["max_order"], "fit.max_order", 0, 200));
  if (f["check_factor"])
    opt.check_factor = static_cast<int>(c.r.integer(f["check_factor"], "fit.check_factor", 1, 64));
  if (f["equilibrium_weight"])
    opt.equilibrium_weight = c.r.number(f["equilibrium_weight"], "fit.equilibrium_weight");
  if (opt.min_order > opt.max_order)
    c.r.fail(f["min_order"], "fit.min_order", "must be <= fit.max_order");
  fail_on_first_rule(c, f, "fit", opt.validate());
}

}  // namespace

const char* to_string(CopRule rule) {
  switch (rule) {
    case CopRule::Centroid: return "centroid";
    case CopRule::Point: return "point";
    case CopRule::PressPull: return "press_pull";
  }
  return "?";
}

const ObjectSpec* Config::find_object(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

std::vector<std::string> advisories(const Config& config, const std::string& path) {
  std::vector<std::string> out;
  for (const ObjectSpec& o : config.objects)
    for (size_t k = 0; k < o.contacts.size() && k < o.cops.size(); ++k) {
      const std::string advice = mechanics::near_contact_advice((o.cops[k] - o.contacts[k]).norm(), o.grid_spacing);
      if (!advice.empty())
        out.push_back(path + ":" + std::to_string(o.config_line) + ": objects '" + o.name + "' contact " +
                      std::to_string(k) + ": " + advice);
    }
  return out;
}

Config load_config(const std::string& path) {
  // Bounded: a config is text of a few kilobytes; a device or a huge file
  // is refused before it is held in memory.
  return parse_config(read_yaml_text(path, kMaxConfigBytes, "config"), path);
}

Config parse_config(const std::string& text, const std::string& path) {
  Ctx c{YamlReader(path), fs::path(path).parent_path()};
  const Node root = parse_one_document(text, path, "config");
  Config cfg;
  cfg.path = path;
  cfg.text = text;
  c.r.check_keys(root, "", {"name", "description", "rho", "classes", "solver", "fit", "defaults", "objects"});
  cfg.name = root["name"] ? c.r.string(root["name"], "name") : fs::path(path).stem().string();
  if (cfg.name.empty() || cfg.name.find_first_of(std::string("/\\ \0", 4)) != std::string::npos)
    c.r.fail(root["name"], "name", "must be a non-empty word (it names the table file)");

  cfg.rho = read_rho(c, root["rho"]);

  const Node classes = root["classes"];
  cfg.classes = read_classes(c, classes);
  if (const Node s = root["solver"]) read_solver(c, s, cfg.solver);
  if (const Node f = root["fit"]) read_fit(c, f, cfg.fit);

  const Node defaults = root["defaults"];
  if (defaults) c.r.check_keys(defaults, "defaults", {"grid_spacing", "cop", "contacts", "peshkin"});

  const Node objects = root["objects"];
  if (!objects.IsDefined()) c.r.fail(objects, "objects", "required: a list of objects");
  c.r.require_sequence(objects, "objects");
  if (objects.size() == 0) c.r.fail(objects, "objects", "needs at least one object");
  std::set<std::string> names;
  const double dense_rho = static_cast<double>(cfg.rho.size()) * cfg.fit.check_factor;
  double task_count = 0.0, total_points = 0.0;
  for (size_t i = 0; i < objects.size(); ++i) {
    const Node o = objects[i];
    const std::string op = idx("objects", i);
    c.r.check_keys(o, op, {"name", "outline", "grid_spacing", "cop", "contacts", "peshkin", "count", "mass"});
    const std::string name = c.r.string(o["name"], op + ".name");
    if (name.empty() || name.find_first_of(std::string("/\\ \0", 4)) != std::string::npos)
      c.r.fail(o["name"], op + ".name", "must be one non-empty word (no spaces, slashes or NUL)");
    if (o["mass"]) c.r.positive(o["mass"], op + ".mass");
    const long count = o["count"] ? c.r.integer(o["count"], op + ".count", 1, kMaxCount) : 1;
    if (!o["outline"]) c.r.fail(o["outline"], op + ".outline", "required: the object's outline");
    const OutlineResult outline = read_outline(c, o["outline"], op + ".outline", count);

    std::string gp, cp, kp, pp;
    const Node grid = pick(o, defaults, "grid_spacing", op, gp);
    const Node cop = pick(o, defaults, "cop", op, cp);
    const Node contacts = pick(o, defaults, "contacts", op, kp);
    const Node peshkin = pick(o, defaults, "peshkin", op, pp);
    const double h = c.r.positive(grid, gp);
    if (!(h >= kMinGridSpacing && h <= kMaxGridSpacing)) c.r.fail(grid, gp, "must be in [1e-05, 10] m");
    for (const Region& region : outline.regions) {
      for (const auto& polygon : region)
        for (const Vec2& v : polygon.vertices)
          if (!(std::abs(v.x()) <= kMaxCoordinate && std::abs(v.y()) <= kMaxCoordinate))
            c.r.fail(o["outline"], op + ".outline",
                     "a vertex lies beyond 100 m of the body origin: coordinates must be in [-100, 100] m");
      const double estimate = geometry::area(region) / (h * h);
      const geometry::Bounds box = geometry::bounding_box(region);
      // An object metres across on a millimetre grid is most often an outline
      // written in millimetres: say so, since lengths are metres everywhere.
      const std::string units_hint = std::max(box.hi.x() - box.lo.x(), box.hi.y() - box.lo.y()) > 2.0
                                         ? " (the outline is " + std::to_string(std::lround(std::max(box.hi.x() - box.lo.x(), box.hi.y() - box.lo.y()))) +
                                               " m across: lengths are in metres; an outline in millimetres needs dividing by 1000)"
                                         : "";
      if (!(estimate <= kMaxSupportPoints))
        c.r.fail(grid, gp,
                 "would give about " + std::to_string(static_cast<long long>(std::min(estimate, 1e18))) +
                     " support points (outline area / spacing^2); the limit is 200000: use a larger spacing" +
                     units_hint);
    }
    const mechanics::PeshkinDisc disc = read_peshkin(c, peshkin, pp);

    for (size_t k = 0; k < outline.regions.size(); ++k) {
      ObjectSpec spec;
      spec.name = count == 1 ? name : name + (k < 10 ? "_0" : "_") + std::to_string(k);
      if (!names.insert(spec.name).second) c.r.fail(o["name"], op + ".name", "object name '" + spec.name + "' is used twice");
      spec.outline_type = outline.type;
      spec.outline = outline.regions[k];
      spec.grid_spacing = h;
      spec.peshkin = disc;
      spec.config_line = YamlReader::line(o);
      spec.contacts = read_contacts(c, contacts, kp, spec.outline,
                                    outline.foot_centres.empty() ? nullptr : &outline.foot_centres[k],
                                    outline.seeds.empty() ? 0 : outline.seeds[k]);
      read_cop(c, cop, cp, spec);
      for (const Vec2& q : spec.cops) {
        const double r = mechanics::peshkin_radius(spec.outline, q);
        const double disc_points = kPi * r * r / (disc.grid_spacing * disc.grid_spacing);
        if (!(disc_points <= kMaxSupportPoints))
          c.r.fail(peshkin.IsDefined() ? peshkin : o, pp.empty() ? op : pp,
                   "the Peshkin disc would get about " +
                       std::to_string(static_cast<long long>(std::min(disc_points, 1e18))) +
                       " points; the limit is 200000: use a larger peshkin.grid_spacing");
      }
      task_count += static_cast<double>(spec.contacts.size() * cfg.classes.size());
      if (task_count * dense_rho > kMaxTaskRho)
        c.r.fail(o, op,
                 "the sweep would solve more than 1e7 (task, rho) pairs (tasks = objects x contacts x classes, "
                 "rho = rho.count x fit.check_factor = " +
                     std::to_string(static_cast<long>(dense_rho)) + "): use fewer objects, contacts or rho");
      spec.support = geometry::discretize_support(spec.outline, h);
      spec.support_outline = spec.outline;
      spec.support_grid_spacing = h;
      const size_t n = spec.support.size();
      total_points += static_cast<double>(n);
      if (total_points > kMaxTotalSupportPoints)
        c.r.fail(o, op, "the objects hold more than 5e6 support points in all: use fewer objects or larger spacings");
      if (n < 3) c.r.fail(grid, gp, "gives only " + std::to_string(n) + " support points; use a smaller spacing");
      for (size_t ci = 0; ci < cfg.classes.size(); ++ci) {
        const auto& bc = cfg.classes[ci];
        if (const std::string broken = mechanics::class_rule_violation(bc, n); !broken.empty())
          c.r.fail(classes[ci], idx("classes", ci), broken + " for object '" + spec.name + "'");
      }
      cfg.objects.push_back(std::move(spec));
    }
  }
  return cfg;
}

}  // namespace pullbounds::config
