// pullbounds-clutter-experiment: seeded cluttered scenes, planned with
// pullbounds::clutter::plan_in_clutter and executed in the true-motion
// simulator with random and adversarial (extreme) distributions of the class.
// Writes DIR/clutter.json (summary), DIR/clutter_scenes.csv (one row per
// scene) and DIR/clutter_figure.json (a few scenes with their covers).
#include "cli.h"
#include "geometry/random.h"
#include "io/atomic_output.h"
#include "progress.h"
#include "pullbounds/angles.h"
#include "pullbounds/clutter_planner.h"
#include "simulate/table_contact.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace {

const char* kUsage =
    "usage: pullbounds-clutter-experiment --table T.h5 [--table T2.h5 ...] --out-dir DIR [--scenes 100]\n"
    "                                     [--seed 2027] [--executions 20] [--figure-scenes 4]\n"
    "  Scene i uses table i mod (number of tables) and, in it, object (i div tables) mod its objects,\n"
    "  class fraction_0.25 where the table has it, else fraction_0.5, else its first. The\n"
    "  workspace is 0.91 x 0.61 m; a wall (x in [0.43, 0.47] m, from the bottom or the top edge,\n"
    "  leaving a 0.22 m gap) separates the start (x in [0.12, 0.3] m) from the goal (x in\n"
    "  [0.62, 0.8] m), and 0-5 more obstacles (3-6 cm) are placed at random away from both; finger\n"
    "  radius 5 mm. Each solved scene is executed --executions times (alternating random and\n"
    "  extreme distributions), each plan segment simulated in 4 pieces, and every simulated pose\n"
    "  tested against every obstacle (outline, finger) and the plan's bounds. Writes\n"
    "  DIR/clutter.json (scenes, solved, collisions, bound_violations, plan_ms_median, plan_ms_p95,\n"
    "  path_length_ratio_median against the obstacle-free plan, executions), DIR/clutter_scenes.csv\n"
    "  and DIR/clutter_figure.json (the first --figure-scenes solved scenes with their covers).\n"
    "  Limits: --scenes 1..100000, --executions 0..1000, --seed 0..2^53.\n"
    "  Exit 0: done with no collision and no bound violation; 3: some; 1: bad input; 2: usage.";

using namespace pullbounds;

struct SceneRecord {
  int scene = 0;
  std::string table, object, class_key;
  ObjectPose start, goal;
  Scene world;
  clutter::ClutterResult result;
  double free_length = 0;
  int executions = 0, collisions = 0, violations = 0;
};

bool inside(const Point2& p, const Polygon2& q) {
  bool in = false;
  for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
    if ((q[i].y > p.y) != (q[j].y > p.y) && p.x < q[j].x + (p.y - q[j].y) * (q[i].x - q[j].x) / (q[i].y - q[j].y))
      in = !in;
  return in;
}

bool cross(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  auto o = [](const Point2& p, const Point2& q, const Point2& r) {
    return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  };
  const double d1 = o(c, d, a), d2 = o(c, d, b), d3 = o(a, b, c), d4 = o(a, b, d);
  return ((d1 >= 0 && d2 <= 0) || (d1 <= 0 && d2 >= 0)) && ((d3 >= 0 && d4 <= 0) || (d3 <= 0 && d4 >= 0));
}

double point_segment(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

// The exact test of one simulated pose: outline polygons against obstacles, finger disc.
bool pose_collides(const std::vector<Polygon2>& placed, const Point2& finger, const Scene& s) {
  for (const Polygon2& q : s.obstacles) {
    if (inside(finger, q)) return true;
    for (size_t k = 0; k < q.size(); ++k)
      if (point_segment(finger, q[k], q[(k + 1) % q.size()]) < s.finger_radius) return true;
    for (const Polygon2& p : placed) {
      if (inside(p[0], q) || inside(q[0], p)) return true;
      for (size_t i = 0; i < p.size(); ++i)
        for (size_t k = 0; k < q.size(); ++k)
          if (cross(p[i], p[(i + 1) % p.size()], q[k], q[(k + 1) % q.size()])) return true;
    }
  }
  return false;
}

Polygon2 box(double cx, double cy, double hx, double hy, double a) {
  Polygon2 q;
  const double c = std::cos(a), s = std::sin(a);
  for (auto [u, v] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}) q.push_back({cx + c * u - s * v, cy + s * u + c * v});
  return q;
}

// Six significant digits, null when not finite (the experiments' JSON).
std::string num(double v) { return cli::json_number(v, 6); }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v[i];
}

std::string polygon_json(const std::vector<Point2>& p) {
  std::string s = "[";
  for (size_t i = 0; i < p.size(); ++i) s += (i ? ", [" : "[") + num(p[i].x) + ", " + num(p[i].y) + "]";
  return s + "]";
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run("pullbounds-clutter-experiment", kUsage, argc, argv, [&] {
    // --table may repeat: collect by hand.
    std::vector<std::string> table_paths;
    std::vector<char*> rest{argv[0]};
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--table" && i + 1 < argc) table_paths.push_back(argv[++i]);
      else rest.push_back(argv[i]);
    }
    cli::Args args(static_cast<int>(rest.size()), rest.data(),
                   {"--out-dir", "--scenes", "--seed", "--executions", "--figure-scenes"}, {});
    if (!args.positionals().empty()) throw cli::UsageError("unexpected argument " + args.positionals()[0]);
    if (table_paths.empty()) throw cli::UsageError("--table T.h5 is required");
    if (table_paths.size() > 16) throw cli::UsageError("--table: at most 16 tables");
    const std::string dir = args.require("--out-dir");
    const int n_scenes = static_cast<int>(args.integer("--scenes", 1, 100000, 100));
    const long seed = args.integer("--seed", 0, 1L << 53, 2027);
    const int n_exec = static_cast<int>(args.integer("--executions", 0, 1000, 20));
    const int n_fig = static_cast<int>(args.integer("--figure-scenes", 0, 100, 4));
    std::vector<Table> tables;
    for (const auto& p : table_paths) tables.push_back(Table::open(p));

    geometry::Random rng(static_cast<uint64_t>(seed));
    const Workspace ws{0.91, 0.61};
    std::vector<SceneRecord> records;
    cli::ProgressLine progress("pullbounds-clutter-experiment");
    for (int i = 0; i < n_scenes; ++i) {
      SceneRecord r;
      r.scene = i;
      const Table& t = tables[static_cast<size_t>(i) % tables.size()];
      const size_t nobj = t.objects().size();
      const ObjectEntry& obj = t.objects()[(static_cast<size_t>(i) / tables.size()) % nobj];
      r.table = t.path();
      r.object = obj.name;
      const auto& keys = t.class_keys();
      r.class_key = std::find(keys.begin(), keys.end(), "fraction_0.25") != keys.end()   ? "fraction_0.25"
                    : std::find(keys.begin(), keys.end(), "fraction_0.5") != keys.end() ? "fraction_0.5"
                                                                                         : keys.front();
      const PullPlanner planner(t, obj.name, r.class_key);
      r.start = {rng.uniform(0.12, 0.3), rng.uniform(0.12, 0.49), rng.uniform(-kPi, kPi)};
      r.goal = {rng.uniform(0.62, 0.8), rng.uniform(0.12, 0.49), rng.uniform(-kPi, kPi)};
      r.world.workspace = ws;
      r.world.finger_radius = 0.005;
      const bool from_bottom = rng.uniform() < 0.5;
      r.world.obstacles.push_back(from_bottom ? Polygon2{{0.43, 0.0}, {0.47, 0.0}, {0.47, 0.39}, {0.43, 0.39}}
                                              : Polygon2{{0.43, 0.22}, {0.47, 0.22}, {0.47, 0.61}, {0.43, 0.61}});
      const int extra = static_cast<int>(rng.uniform(0.0, 6.0));
      double reach = 0;
      for (const auto& poly : obj.outline)
        for (const Point2& v : poly) reach = std::max(reach, std::hypot(v.x, v.y));
      for (int e = 0, tries = 0; e < extra && tries < 200; ++tries) {
        const double cx = rng.uniform(0.05, 0.86), cy = rng.uniform(0.05, 0.56), h = rng.uniform(0.015, 0.03);
        const double a = rng.uniform(0.0, kPi);
        // Away from the start and goal objects (their origin within reach) and the wall's gap.
        if (std::hypot(cx - r.start.x, cy - r.start.y) < reach + h * 1.5 + 0.04) continue;
        if (std::hypot(cx - r.goal.x, cy - r.goal.y) < reach + h * 1.5 + 0.04) continue;
        if (cx > 0.38 && cx < 0.52) continue;
        r.world.obstacles.push_back(box(cx, cy, h, h * rng.uniform(0.5, 1.0), a));
        ++e;
      }
      clutter::ClutterOptions co;
      r.result = clutter::plan_in_clutter(planner, r.start, r.goal, r.world, co);
      Scene free;
      free.workspace = ws;
      const Plan fp = planner.plan(r.start, r.goal, free, co.planner);
      if (fp.best()) r.free_length = fp.best()->guarantee.nodes.back().s;
      if (r.result.has_plan && r.result.status == PlanStatus::Planned) {
        const ContactPlan& b = r.result.plan;
        const size_t k = static_cast<size_t>(b.contact);
        const simulate::TableContact sim(obj, k, r.class_key);
        std::vector<Segment> fine;
        for (const Segment& s : b.segments)
          for (int q = 0; q < 4; ++q) fine.push_back({s.length / 4, s.heading});
        for (int e = 0; e < n_exec; ++e) {
          const std::string spec = (e % 2 ? "extreme:" : "random:") + std::to_string(i * 1000 + e);
          const simulate::TrueMotion motion = sim.motion(simulate::DistributionSpec::parse(spec));
          const auto truth = motion.simulate(planner.contact_position(k, r.start), b.theta_start, fine, 1e-9);
          bool hit = false;
          int viol = 0;
          for (size_t j = 0; j < truth.size(); ++j) {
            const auto& n = truth[j];
            if (!hit && pose_collides(planner.footprint(k).placed({n.x, n.y}, n.theta), {n.x, n.y}, r.world)) hit = true;
            if (j % 4 == 0) {
              const auto& g = b.guarantee.nodes[j / 4].bounds;
              if (n.theta < g.lower - 1e-6 || n.theta > g.upper + 1e-6) ++viol;
            }
          }
          ++r.executions;
          r.collisions += hit;
          r.violations += viol;
        }
      }
      records.push_back(std::move(r));
      progress.update(static_cast<size_t>(i + 1), static_cast<size_t>(n_scenes));
    }
    int solved = 0, collisions = 0, violations = 0, executions = 0, via_ddp = 0, via_sst = 0;
    std::vector<double> ms, ratio;
    for (const auto& r : records) {
      ms.push_back(r.result.milliseconds);
      if (r.result.status != PlanStatus::Planned) continue;
      ++solved;
      via_ddp += r.result.method == "ddp";
      via_sst += r.result.method != "ddp";
      collisions += r.collisions;
      violations += r.violations;
      executions += r.executions;
      if (r.free_length > 0) ratio.push_back(r.result.plan.guarantee.nodes.back().s / r.free_length);
    }
    progress.finish(std::to_string(solved) + " of " + std::to_string(n_scenes) + " scenes solved, " +
                    std::to_string(collisions) + " collisions, " + std::to_string(violations) + " bound violations");
    std::ostringstream js;
    js << "{\n  \"tables\": [";
    for (size_t i = 0; i < table_paths.size(); ++i) js << (i ? ", " : "") << cli::json_string(table_paths[i]);
    js << "],\n  \"seed\": " << seed << ",\n  \"workspace_m\": [0.91, 0.61],\n  \"scenes\": " << n_scenes
       << ",\n  \"solved\": " << solved << ",\n  \"solved_direct\": " << via_ddp << ",\n  \"solved_sst\": " << via_sst
       << ",\n  \"executions\": " << executions << ",\n  \"collisions\": " << collisions
       << ",\n  \"bound_violations\": " << violations << ",\n  \"plan_ms_median\": " << num(quantile(ms, 0.5))
       << ",\n  \"plan_ms_p95\": " << num(quantile(ms, 0.95)) << ",\n  \"path_length_ratio_median\": "
       << num(quantile(ratio, 0.5))
       << ",\n  \"conventions\": \"plan_ms: wall time of plan_in_clutter per scene (direct route, then SST), all "
          "scenes; path_length_ratio: contact path length over the obstacle-free plan's, solved scenes; collisions: "
          "executions in which some simulated pose (each plan segment in 4 pieces) met an obstacle (outline or "
          "finger); bound_violations: simulated theta outside the plan's bounds by more than 1e-6 rad at a node\"\n}\n";
    std::ostringstream csv;
    csv << "scene,object,class,status,method,contact,obstacles,plan_ms,length_m,free_length_m,final_width_deg,"
           "sst_iterations,executions,collisions,violations\n";
    for (const auto& r : records) {
      char line[400];
      const bool p = r.result.has_plan;
      std::snprintf(line, sizeof line, "%d,%s,%s,%s,%s,%d,%zu,%.3f,%s,%.6f,%s,%ld,%d,%d,%d\n", r.scene,
                    cli::csv_field(r.object).c_str(),
                    r.class_key.c_str(), to_string(r.result.status), r.result.method.c_str(),
                    p ? r.result.plan.contact : -1, r.world.obstacles.size(), r.result.milliseconds,
                    p ? num(r.result.plan.guarantee.nodes.back().s).c_str() : "",
                    r.free_length, p ? num(r.result.plan.guarantee.final_bounds().width() * 180 / kPi).c_str() : "",
                    r.result.iterations, r.executions, r.collisions, r.violations);
      csv << line;
    }
    // A few solved scenes with their covers, for tools/plot_clutter.py.
    std::ostringstream fig;
    fig << "{\"scenes\": [";
    int shown = 0;
    for (const auto& r : records) {
      if (shown >= n_fig || r.result.status != PlanStatus::Planned) continue;
      const Table& t = tables[static_cast<size_t>(r.scene) % tables.size()];
      const PullPlanner planner(t, r.object, r.class_key);
      const size_t k = static_cast<size_t>(r.result.plan.contact);
      std::vector<std::vector<PaddedHull>> covers;
      check_clearance(r.world, planner.footprint(k), r.result.plan.guarantee, {}, &covers);
      fig << (shown ? ",\n" : "\n") << "{\"scene\": " << r.scene << ", \"object\": " << cli::json_string(r.object)
          << ", \"method\": " << cli::json_string(r.result.method) << ", \"obstacles\": [";
      for (size_t o = 0; o < r.world.obstacles.size(); ++o) fig << (o ? ", " : "") << polygon_json(r.world.obstacles[o]);
      fig << "], \"path\": ";
      std::vector<Point2> path;
      for (const auto& n : r.result.plan.guarantee.nodes) path.push_back({n.x, n.y});
      fig << polygon_json(path) << ", \"start\": "
          << polygon_json(planner.footprint(k).placed(planner.contact_position(k, r.start), r.result.plan.theta_start)[0])
          << ", \"goal\": "
          << polygon_json(planner.footprint(k).placed(planner.contact_position(k, r.goal), r.result.plan.theta_target)[0])
          << ", \"covers\": [";
      bool first = true;
      for (size_t s = 0; s < covers.size(); s += 3)  // every third segment keeps the file small
        for (const PaddedHull& h : covers[s]) {
          fig << (first ? "" : ", ") << "{\"hull\": " << polygon_json(h.points) << ", \"radius\": " << num(h.radius) << "}";
          first = false;
        }
      fig << "]}";
      ++shown;
    }
    fig << "\n], \"units\": \"m\"}\n";
    std::filesystem::create_directories(dir);
    io::write_text_atomically(dir + "/clutter.json", js.str());
    io::write_text_atomically(dir + "/clutter_scenes.csv", csv.str());
    io::write_text_atomically(dir + "/clutter_figure.json", fig.str());
    std::cout << js.str();
    return collisions == 0 && violations == 0 ? 0 : 3;
  });
}
