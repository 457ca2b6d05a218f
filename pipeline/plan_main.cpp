// pullbounds-plan: a convergent pull from a start to a goal object pose
// (a stable interface: flags, JSON keys, CSV columns). Prints one JSON line; writes the plan as CSV.
#include "cli.h"
#include "json_output.h"
#include "config/scene_yaml.h"
#include "pullbounds/clutter_planner.h"
#include "io/atomic_output.h"
#include "pullbounds/angles.h"
#include "pullbounds/planner.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace {
const char* kUsage =
    "usage: pullbounds-plan --table T.h5 --start x,y,psi --goal x,y,psi [--workspace W,H]\n"
    "                       [--class C] [--object NAME] [--contact K] [--steps N]\n"
    "                       [--d-max M] [--weights KX,KY,KU,KL] [--delta DX,DY,DU,DL]\n"
    "                       [--lambda L] [--radii R1,R2,...] [--obstacles SCENE.yaml]\n"
    "                       [--finger-radius R] [--goal-tolerance-deg T] [-o PLAN.csv]\n"
    "  Poses are object poses: body-frame origin (m) and body rotation psi (rad). The workspace\n"
    "  is the rectangle [0, W] x [0, H] (m). Plans every contact (or only K), keeps the lowest-cost\n"
    "  plan whose contact path stays inside the workspace, and prints one JSON line: status,\n"
    "  contact, cost (with the guaranteed bounds), planning_ms, the guaranteed final theta interval (rad, docs/theory.md §2 theta of the\n"
    "  chosen contact) and the final body-rotation interval psi (rad). PLAN.csv has one row per\n"
    "  step: i,d,phi,x,y,u_pred,l_pred,lower,upper,object,contact,class (m, rad; u_pred/l_pred are\n"
    "  the optimiser's first-order bounds, lower/upper the guaranteed ones, both theta, at the end\n"
    "  of step i; row 0 is the start; the last three name what was planned, for\n"
    "  pullbounds-simulate --plan). Defaults: C the table's first class, N = 100, d_max = 0.01 m,\n"
    "  weights 5000,5000,1000,1000,\n"
    "  delta 0.01,0.01,0.02,0.02 (m, m, rad, rad), lambda 40, Dubins radii 0.05,0.1,0.2 m.\n"
    "  Limits: x, y in [-1e4, 1e4] m (a start or goal outside the workspace: no plan), psi in\n"
    "  [-1000, 1000] rad, W, H in (0, 1e4] m; the planner's own rules (PlannerOptions::validate,\n"
    "  reported with the flag): N 1..100000, M in [1e-6, 1] m, weights and lambda in [0, 1e9],\n"
    "  deltas in [1e-9, 1e3], 1..16 radii in [1e-4, 100] m.\n"
    "  --obstacles: a scene file (configs/scenes/README.md: obstacles, optional finger_radius and\n"
    "  workspace; the flags win): a plan is kept only if every segment is proven clear of every\n"
    "  obstacle for every motion its bounds allow (pullbounds/swept_footprint.h) and it reaches the\n"
    "  goal's contact position within 5 mm; where the direct route (Dubins + DDP) is blocked, OMPL's\n"
    "  SST searches over the certified bounds (pullbounds/clutter_planner.h; JSON: method ddp, sst\n"
    "  or sst+ddp, sst_iterations). --finger-radius R in [0, 1] m (default 0).\n"
    "  --goal-tolerance-deg T in (0, 180]: the plan must prove |theta - goal| <= T at the end,\n"
    "  pulling a straight approach into the goal where needed (JSON: goal_deviation_deg).\n"
    "  Exit 0: planned; 3: a result without a plan: status no_plan_inside_workspace,\n"
    "  no_collision_free_plan or cannot_guarantee (then with the best plan found); 1: bad input;\n"
    "  2: usage.";

}  // namespace

int main(int argc, char** argv) {
  using namespace pullbounds;
  return cli::run("pullbounds-plan", kUsage, argc, argv, [&] {
    cli::Args args(argc, argv,
                   {"--table", "--start", "--goal", "--workspace", "--class", "--object", "--contact", "--steps",
                    "--d-max", "--weights", "--delta", "--lambda", "--radii", "-o", "--output", "--obstacles",
                    "--finger-radius", "--goal-tolerance-deg"},
                   {});
    if (!args.positionals().empty()) throw cli::UsageError("unexpected argument " + args.positionals()[0]);
    const Table table = Table::open(args.require("--table"));
    std::string object;
    if (auto o = args.get("--object")) object = *o;
    else if (table.objects().size() == 1) object = table.objects().front().name;
    else throw cli::UsageError("--object: the table has several objects; name one");
    // The default class is the table's first: every table has it.
    const std::string cls = args.get("--class").value_or(table.class_keys().at(0));
    const PullPlanner planner(table, object, cls);
    const auto s = cli::parse_numbers(args.require("--start"), 3, "--start x,y,psi", -1e4, 1e4, "m, m, rad");
    const auto g = cli::parse_numbers(args.require("--goal"), 3, "--goal x,y,psi", -1e4, 1e4, "m, m, rad");
    if (!(std::abs(s[2]) <= 1000.0 && std::abs(g[2]) <= 1000.0))
      throw cli::UsageError("--start/--goal psi must be in [-1000, 1000] rad");
    Scene scene;
    if (auto f = args.get("--obstacles")) scene = config::load_scene(*f);
    if (args.get("--finger-radius")) scene.finger_radius = args.number("--finger-radius", 0.0, 1.0, "m", 0.0);
    std::optional<Workspace> ws = scene.workspace;
    if (auto w = args.get("--workspace")) {
      const auto wh = cli::parse_numbers(*w, 2, "--workspace W,H", 0.0, 1e4, "m");
      if (!(wh[0] > 0 && wh[1] > 0)) throw cli::UsageError("--workspace W,H must be positive (metres)");
      ws = Workspace{wh[0], wh[1]};
    }
    // The flags fill PlannerOptions; its validate() holds the rules (ranges,
    // counts), so the only checks here are that each value is a number the
    // field can hold. The first broken rule is reported with its flag.
    PlannerOptions opt;
    constexpr double kAny = 1e300;  // finite
    opt.steps = static_cast<int>(args.integer("--steps", std::numeric_limits<int>::min(),
                                              std::numeric_limits<int>::max(), opt.steps));
    opt.ddp.d_max = args.number("--d-max", -kAny, kAny, "m", opt.ddp.d_max);
    if (auto w = args.get("--weights")) {
      const auto k = cli::parse_numbers(*w, 4, "--weights KX,KY,KU,KL", -kAny, kAny, "");
      opt.cost.weights = Eigen::Vector4d(k[0], k[1], k[2], k[3]);
    }
    if (auto w = args.get("--delta")) {
      const auto d = cli::parse_numbers(*w, 4, "--delta DX,DY,DU,DL", -kAny, kAny, "m, m, rad, rad");
      opt.cost.delta = Eigen::Vector4d(d[0], d[1], d[2], d[3]);
    }
    opt.cost.lambda = args.number("--lambda", -kAny, kAny, "1/m^2", opt.cost.lambda);
    if (args.get("--goal-tolerance-deg"))
      opt.goal_tolerance = args.number("--goal-tolerance-deg", 1e-9, 180.0, "deg", 0.0) * kPi / 180.0;
    if (auto r = args.get("--radii")) {
      opt.turning_radii.clear();
      std::stringstream rs(*r);
      for (std::string item; std::getline(rs, item, ',');) {
        if (opt.turning_radii.size() > PlannerOptions::kMaxTurningRadii)  // bounds the parse; validate() says the rule
          break;
        opt.turning_radii.push_back(cli::parse_number(item, "--radii", -kAny, kAny, "m"));
      }
    }
    const std::vector<std::pair<std::string, std::string>> flag_of = {
        {"steps", "--steps"},        {"ddp.d_max", "--d-max"}, {"cost.weights", "--weights"},
        {"cost.delta", "--delta"},   {"cost.lambda", "--lambda"}, {"turning_radii", "--radii"}};
    for (const std::string& broken : opt.validate()) {
      for (const auto& [field, flag] : flag_of)
        if (broken.rfind("PlannerOptions::" + field, 0) == 0) throw cli::UsageError(flag + ": " + broken);
      throw std::invalid_argument(broken);  // a rule no flag sets: a bug here, not a usage error
    }
    const ObjectPose start{s[0], s[1], s[2]}, goal{g[0], g[1], g[2]};
    if (auto k = args.get("--contact")) {
      const long kk = args.integer("--contact", 0, static_cast<long>(planner.contacts()) - 1);
      if (!planner.feasible(static_cast<size_t>(kk)))
        throw EmptyClassError("class '" + cls + "' is empty at contact " + *k);
      opt.contacts = {static_cast<size_t>(kk)};
    }
    scene.workspace = ws;
    Plan plan;
    std::string method = "ddp";
    long iterations = 0;
    if (!scene.obstacles.empty()) {
      // Among obstacles: the route above first, then SST (pullbounds/clutter_planner.h).
      clutter::ClutterOptions co;
      co.planner = opt;
      const clutter::ClutterResult r = clutter::plan_in_clutter(planner, start, goal, scene, co);
      plan = r.as_plan();
      method = r.method;
      iterations = r.iterations;
    } else {
      plan = planner.plan(start, goal, scene, opt);
    }
    std::string line = cli::to_json(plan, object, class_key_of(cls), goal);
    if (!scene.obstacles.empty()) {
      line.pop_back();  // '}'
      line += ",\"obstacles\":" + std::to_string(scene.obstacles.size()) + ",\"method\":\"" + method +
              "\",\"sst_iterations\":" + std::to_string(iterations) + "}";
    }
    std::cout << line << "\n";

    const auto out = args.get("-o") ? args.get("-o") : args.get("--output");
    if (out) io::refuse_output_equal_to_input(*out, {args.require("--table")});
    if (out && plan.best()) {
      const ContactPlan& b = *plan.best();
      {
        std::ostringstream f;
        // The last three columns name what was planned, so that
        // pullbounds-simulate --plan can replay the file alone.
        f << "i,d,phi,x,y,u_pred,l_pred,lower,upper,object,contact,class\n";
        const std::string what = "," + cli::csv_field(object) + "," + std::to_string(b.contact) + "," + class_key_of(cls);
        char line[320];
        for (size_t i = 0; i < b.ddp.X.size(); ++i) {
          const double d = i ? b.ddp.U[i - 1][0] : 0.0, phi = i ? b.ddp.U[i - 1][1] : b.ddp.U[0][1];
          const auto& X = b.ddp.X[i];
          const auto& G = b.guarantee.nodes[i].bounds;
          std::snprintf(line, sizeof line, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", i, d, phi, X[0],
                        X[1], X[2], X[3], G.lower, G.upper);
          f << line << what << "\n";
        }
        io::write_text_atomically(*out, f.str());
      }
    }
    return plan.status == PlanStatus::Planned ? 0 : 3;  // a CannotGuarantee plan is still written
  });
}
