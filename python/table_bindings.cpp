// pullbounds.Table, pullbounds.Curves, pullbounds.propagate, pullbounds.plan.
#include "bindings.h"

#include "pullbounds/planner.h"
#include "pullbounds/clutter_planner.h"
#include "pullbounds/angles.h"

#include <pybind11/stl.h>

#include <cmath>
#include <optional>

namespace pullbounds::python {

const BoundPropagator& Curves::get_propagator() const {
  if (!propagator) {
    if (!curves->feasible)
      throw EmptyClassError("class '" + curves->class_key + "' is empty at this contact: no bounds to propagate");
    propagator = std::make_shared<const BoundPropagator>(*curves);
  }
  return *propagator;
}

namespace {
// Strings, bytes or booleans anywhere in nested lists or tuples.
bool holds_non_number(py::handle v, int depth = 0) {
  if (PyUnicode_Check(v.ptr()) || PyBytes_Check(v.ptr()) || PyBool_Check(v.ptr())) return true;
  if (depth < 4 && (PyList_Check(v.ptr()) || PyTuple_Check(v.ptr())))
    for (py::handle e : v)
      if (holds_non_number(e, depth + 1)) return true;
  return false;
}
}  // namespace

Array numeric_array(py::handle value, const char* what) {
  if (holds_non_number(value))
    throw py::type_error(std::string(what) + ": expected numbers, got a string, bytes or a bool");
  py::array raw = py::array::ensure(value);
  if (!raw) {
    PyErr_Clear();
    throw py::type_error(std::string(what) + ": expected a number or an array of numbers");
  }
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(std::string(what) + ": expected numbers, got an array of dtype " +
                         std::string(py::str(raw.dtype())));
  Array a = Array::ensure(raw);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string(what) + ": expected a number or an array of numbers");
  }
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(d[i])) throw py::value_error(std::string(what) + ": every number must be finite");
  return a;
}

size_t index_of(py::handle value, const char* what) {
  if (PyBool_Check(value.ptr()) || PyFloat_Check(value.ptr()) || !PyIndex_Check(value.ptr()))
    throw py::type_error(std::string(what) + ": expected an integer index");
  const long long i = py::cast<long long>(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr())));
  if (i < 0) throw py::value_error(std::string(what) + ": must be >= 0");
  return static_cast<size_t>(i);
}

std::string path_of_text(const std::string& path, const char* what) {
  if (path.find('\0') != std::string::npos) throw py::value_error(std::string(what) + ": contains a NUL byte");
  return path;
}

std::vector<std::array<double, 2>> points_of(py::handle value, const char* what) {
  Array a = numeric_array(value, what);
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw py::value_error(std::string(what) + ": expected shape (n, 2), got " + std::string(py::str(py::tuple(py::cast(
                              std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))));
  std::vector<std::array<double, 2>> out(static_cast<size_t>(a.shape(0)));
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = {a.at(static_cast<py::ssize_t>(i), 0), a.at(static_cast<py::ssize_t>(i), 1)};
  return out;
}

std::vector<double> numbers_of(py::handle value, size_t n, const char* what) {
  Array a = numeric_array(value, what);
  if (a.ndim() != 1 || static_cast<size_t>(a.size()) != n)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) + " numbers");
  return std::vector<double>(a.data(), a.data() + n);
}

namespace {

Array vector_array(const std::vector<double>& v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// (n + 1, 5): s, x, y, lower, upper.
Array node_array(const BoundsAlongPath& b) {
  Array a({static_cast<py::ssize_t>(b.nodes.size()), py::ssize_t{5}});
  double* o = a.mutable_data();
  for (const auto& n : b.nodes) {
    *o++ = n.s;
    *o++ = n.x;
    *o++ = n.y;
    *o++ = n.bounds.lower;
    *o++ = n.bounds.upper;
  }
  return a;
}

std::vector<Segment> path_of(py::handle path) {
  const auto rows = points_of(path, "path (d, phi)");
  if (rows.empty()) throw py::value_error("path: give at least one segment");
  if (rows.size() > PathLimits::kMaxSegments) throw py::value_error("path: at most 1e6 segments");
  std::vector<Segment> out;
  double total = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const double d = rows[i][0], phi = rows[i][1];
    if (const PathRuleViolation v = check_segment(d, phi, total); !v.ok()) {
      char value[48] = "";
      if (v.field != "path") std::snprintf(value, sizeof value, "%s = %.9g: ", v.field.c_str(), v.field == "d" ? d : phi);
      throw py::value_error("path row " + std::to_string(i) + ": " + value + v.rule);
    }
    total += d;
    out.push_back({d, phi});
  }
  return out;
}

// One fit of `c` at rho (float or array); an empty class has no fits.
py::object evaluate_fit(const Curves& c, const FourierSeries& f, py::handle rho) {
  if (!c.curves->feasible) throw EmptyClassError("class '" + c.curves->class_key + "' is empty at this contact");
  return map_rho(rho, "rho", [&f](double x) { return f.value(x); });
}

py::object evaluate_certified(const Curves& c, bool upper, py::handle rho) {
  if (!c.curves->feasible) throw EmptyClassError("class '" + c.curves->class_key + "' is empty at this contact");
  const CertifiedCurve& curve = upper ? c.get_propagator().certified_upper() : c.get_propagator().certified_lower();
  return map_rho(rho, "rho", [&curve](double x) { return curve.value(x); });
}

}  // namespace

PlannerOptions planner_options(int steps, double d_max, std::optional<std::vector<double>> turning_radii,
                               std::optional<py::object> weights, std::optional<py::object> delta,
                               std::optional<double> lambda, int threads) {
  PlannerOptions o;
  o.steps = steps;
  o.ddp.d_max = d_max;
  o.threads = threads;
  if (turning_radii) o.turning_radii = *turning_radii;
  if (weights) {
    const auto k = numbers_of(*weights, 4, "weights (kx, ky, ku, kl)");
    o.cost.weights = Eigen::Vector4d(k[0], k[1], k[2], k[3]);
  }
  if (delta) {
    const auto d = numbers_of(*delta, 4, "delta (dx, dy, du, dl)");
    o.cost.delta = Eigen::Vector4d(d[0], d[1], d[2], d[3]);
  }
  if (lambda) o.cost.lambda = *lambda;
  return o;
}

namespace {

PlanResult plan(const Table& table, const std::string& object, py::handle start, py::handle goal,
                py::object workspace, std::optional<std::string> class_key, int steps, double d_max,
                std::optional<std::vector<size_t>> contacts, std::optional<std::vector<double>> turning_radii,
                std::optional<py::object> weights, std::optional<py::object> delta, std::optional<double> lambda,
                int threads, py::object obstacles, double finger_radius, std::optional<double> goal_tolerance_deg) {
  PlannerOptions o = planner_options(steps, d_max, turning_radii, weights, delta, lambda, threads);
  if (contacts) o.contacts = *contacts;
  if (goal_tolerance_deg) {
    if (!(*goal_tolerance_deg > 0 && *goal_tolerance_deg <= 180))
      throw py::value_error("goal_tolerance_deg must be in (0, 180] deg");
    o.goal_tolerance = *goal_tolerance_deg * kPi / 180.0;
  }
  // The default class is the table's first: every table has it.
  const PullPlanner planner(table, object, class_key ? *class_key : table.class_keys().at(0));
  for (size_t k : o.contacts)
    if (k >= planner.contacts() || !planner.feasible(k))
      throw py::value_error("contacts: " + std::to_string(k) + " is not a contact whose class is non-empty");
  return run_plan(planner, start, goal, workspace, o, obstacles, finger_radius);
}

}  // namespace

PlanResult run_plan(const PullPlanner& planner, py::handle start, py::handle goal, py::object workspace,
                    const PlannerOptions& o, py::object obstacles, double finger_radius) {
  const auto s = numbers_of(start, 3, "start (x, y, psi)");
  const auto g = numbers_of(goal, 3, "goal (x, y, psi)");
  std::optional<Workspace> ws;
  if (!workspace.is_none()) {
    const auto wh = numbers_of(workspace, 2, "workspace (width, height)");
    if (!(wh[0] > 0 && wh[1] > 0 && wh[0] <= 1e4 && wh[1] <= 1e4))
      throw py::value_error("workspace: width and height must be in (0, 1e4] m");
    ws = Workspace{wh[0], wh[1]};
  }
  Scene scene;
  scene.workspace = ws;
  scene.finger_radius = finger_radius;
  if (!obstacles.is_none()) {
    size_t i = 0;
    for (py::handle h : obstacles) {
      if (++i > Scene::kMaxObstacles) throw py::value_error("obstacles: at most 1000 polygons");
      const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
      if (!a || a.ndim() != 2 || a.shape(1) != 2)
        throw py::value_error("obstacles[" + std::to_string(i - 1) + "]: an (n, 2) array of x, y (m)");
      Polygon2 q;
      for (py::ssize_t j = 0; j < a.shape(0) && j <= static_cast<py::ssize_t>(Scene::kMaxVertices); ++j)
        q.push_back({a.at(j, 0), a.at(j, 1)});
      scene.obstacles.push_back(std::move(q));
    }
  }
  if (const auto broken = scene.validate(); !broken.empty()) {
    std::string m;
    for (const std::string& b : broken) m += (m.empty() ? "" : "; ") + b;
    throw py::value_error(m);
  }
  Plan p;
  std::string method = "ddp";
  {
    py::gil_scoped_release release;
    if (scene.obstacles.empty()) {
      p = planner.plan({s[0], s[1], s[2]}, {g[0], g[1], g[2]}, scene, o);
    } else {
      clutter::ClutterOptions co;
      co.planner = o;
      const clutter::ClutterResult cr = clutter::plan_in_clutter(planner, {s[0], s[1], s[2]}, {g[0], g[1], g[2]}, scene, co);
      p = cr.as_plan();
      method = cr.method;
    }
  }
  PlanResult r;
  r.status = to_string(p.status);
  r.message = p.message;
  r.planning_ms = p.milliseconds;
  r.contacts_planned = static_cast<int>(p.candidates.size());
  if (const ContactPlan* b = p.best()) {
    r.contact = b->contact;
    r.cost = b->guaranteed_cost;
    r.predicted_cost = b->ddp.cost;
    r.dubins_word = b->dubins_word;
    r.ddp_status = to_string(b->ddp.status);
    r.theta_target = b->theta_target;
    r.controls = Array({static_cast<py::ssize_t>(b->ddp.U.size()), py::ssize_t{2}});
    double* c = r.controls.mutable_data();
    for (const auto& u : b->ddp.U) {
      *c++ = u[0];
      *c++ = u[1];
    }
    r.predicted = node_array(b->guarantee);
    r.method = method;
    r.clearance = b->clearance.message();
    r.goal_deviation_deg = b->goal_deviation * 180.0 / kPi;
    if (!planner.object().outline.empty()) {
      std::vector<std::vector<PaddedHull>> covers;
      check_clearance(scene, planner.footprint(static_cast<size_t>(b->contact)), b->guarantee, o.footprint, &covers);
      for (const auto& seg : covers) {
        py::list pieces;
        for (const PaddedHull& h : seg) {
          Array a({static_cast<py::ssize_t>(h.points.size()), py::ssize_t{2}});
          double* d = a.mutable_data();
          for (const Point2& q : h.points) *d++ = q.x, *d++ = q.y;
          pieces.append(py::make_tuple(a, h.radius));
        }
        r.footprints.append(pieces);
      }
    }
  } else {
    r.controls = Array(std::vector<py::ssize_t>{0, 2});
    r.predicted = Array(std::vector<py::ssize_t>{0, 5});
  }
  return r;
}

namespace {
// propagate() and plan() over a loaded table, and the plan's result.
void bind_propagation_and_plan(py::module_& m) {
  m.def(
      "propagate",
      [](const Curves& curves, py::handle contact_xy, py::handle bounds, py::handle path, double tolerance,
         const std::string& rates) {
        const auto c = numbers_of(contact_xy, 2, "contact_xy (x, y)");
        const auto b = numbers_of(bounds, 2, "bounds (lower, upper)");
        const std::vector<Segment> segments = path_of(path);
        if (!(tolerance >= 1e-14 && tolerance <= 1e-2)) throw py::value_error("tolerance must be in [1e-14, 1e-2] rad");
        if (rates != "certified" && rates != "fits") throw py::value_error("rates must be 'certified' or 'fits'");
        const BoundPropagator& p = curves.get_propagator();
        PropagationOptions o;
        o.tolerance = tolerance;
        o.rates = rates == "fits" ? Rates::Fits : Rates::Certified;
        BoundsAlongPath r;
        {
          py::gil_scoped_release release;
          r = p.propagate({c[0], c[1]}, {b[0], b[1]}, segments, o);
        }
        return node_array(r);
      },
      py::arg("curves"), py::arg("contact_xy"), py::arg("bounds"), py::arg("path"), py::arg("tolerance") = 1e-7,
      py::arg("rates") = "certified",
      R"(Guaranteed orientation bounds along a pull (docs/theory.md §5).

curves: a Curves; contact_xy: the contact's start (x, y), world, m;
bounds: (lower, upper) of theta at the start, rad (theta: world angle of
contact -> CoP); path: (n, 2) array of segments (d, phi): length m, world
heading rad. Returns an (n + 1, 5) array of s, x, y, lower, upper
(m, m, m, rad, rad): row 0 the start, row i after segment i - 1, the same
numbers as the C++ BoundPropagator. rates: 'certified' (default: the exact
flow of the piecewise-linear bound under min(fit, cells)) or 'fits'
(Dormand-Prince at tolerance, rad per step).)");

  py::class_<PlanResult>(m, "PlanResult", "Result of pullbounds.plan")
      .def_readonly("status", &PlanResult::status,
                    "'planned', 'no_plan_inside_workspace', 'no_feasible_contact', 'no_collision_free_plan' or "
                    "'cannot_guarantee'")
      .def_readonly("message", &PlanResult::message, "why there is no plan, '' when planned")
      .def_readonly("contact", &PlanResult::contact, "index of the chosen contact (None without a plan)")
      .def_readonly("controls", &PlanResult::controls, "(N, 2): d (m), phi (rad, world heading) per step")
      .def_readonly("predicted", &PlanResult::predicted,
                    "(N + 1, 5): s, x, y, lower, upper (m, m, m, rad, rad): the guaranteed bounds along the plan")
      .def_readonly("cost", &PlanResult::cost, "final cost with the guaranteed bounds (how plans are ranked)")
      .def_readonly("predicted_cost", &PlanResult::predicted_cost, "the optimiser's first-order cost")
      .def_readonly("theta_target", &PlanResult::theta_target, "goal theta of the chosen contact, rad")
      .def_readonly("dubins_word", &PlanResult::dubins_word, "the Dubins path type of the chosen start, e.g. 'LSR'")
      .def_readonly("ddp_status", &PlanResult::ddp_status, "how the DDP solve of the chosen plan ended, e.g. 'converged'")
      .def_readonly("planning_ms", &PlanResult::planning_ms, "wall time of the whole plan, ms")
      .def_readonly("contacts_planned", &PlanResult::contacts_planned, "how many contacts were planned")
      .def_readonly("method", &PlanResult::method, "'ddp' (direct route), 'sst' or 'sst+ddp' (among obstacles)")
      .def_readonly("clearance", &PlanResult::clearance, "'clear', or which segment may touch which obstacle")
      .def_readonly("goal_deviation_deg", &PlanResult::goal_deviation_deg,
                    "guaranteed max |theta - goal| at the end, deg")
      .def_readonly("footprints", &PlanResult::footprints,
                    "per segment, the swept footprint's cover: a list of (hull (n, 2), radius) (m): the object "
                    "lies in the union of each convex hull grown by its radius, for every admissible motion")
      .def("usable", [](const PlanResult& r) { return r.status == "planned"; }, "True when status is 'planned'")
      .def("__repr__", [](const PlanResult& r) {
        return "<pullbounds.PlanResult " + r.status + (r.contact ? " contact " + std::to_string(*r.contact) : "") + ">";
      });

  m.def("plan", &plan, py::arg("table"), py::arg("object"), py::arg("start"), py::arg("goal"),
        py::arg("workspace") = py::none(), py::kw_only(), py::arg("class_key") = py::none(),
        py::arg("steps") = 100, py::arg("d_max") = 0.01, py::arg("contacts") = py::none(),
        py::arg("turning_radii") = py::none(), py::arg("weights") = py::none(), py::arg("delta") = py::none(),
        py::arg("lambda_") = py::none(), py::arg("threads") = 0, py::arg("obstacles") = py::none(),
        py::arg("finger_radius") = 0.0, py::arg("goal_tolerance_deg") = py::none(),
        R"(A convergent pull from start to goal (docs/theory.md §7), as pullbounds-plan.

start, goal: object poses (x, y, psi): body origin in the world (m) and body
rotation (rad); workspace: (width, height) of [0, W] x [0, H] (m) or None.
Options: class_key (default: the table's first class), steps N, d_max (m
per step), contacts (indices to consider), turning_radii (m), weights (kx, ky, ku, kl), delta (m, m, rad,
rad), lambda_ (1/m^2), threads (0: all cores). obstacles: a list of (n, 2)
arrays (solid polygons, world frame, m) and finger_radius (m): the plan must
be proven clear of them for every admissible motion (docs/planning.md),
searched by OMPL's SST where the direct route is blocked. goal_tolerance_deg:
the plan must prove |theta - goal| <= T at the end ('cannot_guarantee'
otherwise). Invalid options raise ValueError listing every broken rule.)");
}

}  // namespace

void bind_table(py::module_& m) {
  py::class_<Curves>(m, "Curves", R"(Bounds of one class at one contact: samples, fits, certified cells.

upper(rho) / lower(rho): the conservative fits alpha_hat >= omega_hi and
beta_hat <= omega_lo, proven at every rho (docs/theory.md §6, §9); certified_upper /
certified_lower: the tighter min(fit, cell envelope) / max(...), also
proven at every rho (propagate() integrates them by default); rho in rad (a float
or an array of any shape), result in rad per metre of contact travel (CCW
positive), same shape. rho, omega_lo, omega_hi: the samples (rad, rad/m).)")
      .def("upper", [](const Curves& c, py::handle rho) { return evaluate_fit(c, c.curves->upper, rho); },
           py::arg("rho"), "alpha_hat(rho), rad/m; rho in rad (float or array)")
      .def("lower", [](const Curves& c, py::handle rho) { return evaluate_fit(c, c.curves->lower, rho); },
           py::arg("rho"), "beta_hat(rho), rad/m; rho in rad (float or array)")
      .def(
          "certified_upper", [](const Curves& c, py::handle rho) { return evaluate_certified(c, true, rho); },
          py::arg("rho"),
          "min(alpha_hat, cell envelope)(rho), rad/m: an upper bound proven at every rho and never above "
          "upper(rho) (pullbounds/cell_envelope.h); rho in rad (float or array)")
      .def(
          "certified_lower", [](const Curves& c, py::handle rho) { return evaluate_certified(c, false, rho); },
          py::arg("rho"), "max(beta_hat, cell envelope)(rho), rad/m: the certified lower bound")
      .def_property_readonly("rho", [](const Curves& c) { return vector_array(c.rho); }, "sample grid, rad")
      .def_property_readonly("omega_lo", [](const Curves& c) { return vector_array(c.curves->omega_lo); },
                             "beta at the samples, rad/m")
      .def_property_readonly("omega_hi", [](const Curves& c) { return vector_array(c.curves->omega_hi); },
                             "alpha at the samples, rad/m")
      .def_property_readonly("feasible", [](const Curves& c) { return c.curves->feasible; },
                             "False: the class is empty at this contact (no fits)")
      .def_property_readonly("class_key", [](const Curves& c) { return c.curves->class_key; },
                             "the class as tables key it: 'exact', 'fraction_F' or 'peshkin'")
      .def_property_readonly("contact", [](const Curves& c) { return py::make_tuple(c.contact.x, c.contact.y); },
                             "contact point, body frame, m")
      .def_property_readonly("cop", [](const Curves& c) { return py::make_tuple(c.cop.x, c.cop.y); },
                             "centre of pressure, body frame, m")
      .def_property_readonly("cell_rho", [](const Curves& c) { return vector_array(c.curves->cells.rho); },
                             "certified cell edges, rad")
      .def_property_readonly("dominates", [](const Curves& c) { return std::string(to_string(c.curves->dominates)); },
                             "what the fits are proven to dominate: 'inner_cells' or 'outer' (also the "
                             "continuous object's outer cells, docs/theory.md §10)")
      .def_property_readonly("outer_cell_rho", [](const Curves& c) { return vector_array(c.curves->outer_cells.rho); },
                             "outer cell edges, rad (empty unless dominates == 'outer')")
      .def_property_readonly("n_points", [](const Curves& c) { return c.curves->n_points; },
                             "number of support points the bounds were computed for")
      .def("__repr__", [](const Curves& c) {
        return "<pullbounds.Curves " + c.curves->class_key + (c.curves->feasible ? "" : " (empty class)") + " at (" +
               std::to_string(c.contact.x) + ", " + std::to_string(c.contact.y) + ") m>";
      });

  py::class_<Table, std::shared_ptr<Table>>(m, "Table", R"(A validated bound table (tables/SCHEMA.md).

Table.open(path) checks everything it loads (schema, shapes, digests, and
that every fit dominates its certified cells) and raises TableError naming
the file and dataset otherwise.)")
      .def_static(
          "open",
          [](const std::string& path) { return std::make_shared<Table>(Table::open(path_of_text(path, "path"))); },
          py::arg("path"))
      .def("objects", [](const Table& t) {
        std::vector<std::string> names;
        for (const auto& o : t.objects()) names.push_back(o.name);
        return names;
      }, "object names")
      .def("contacts", [](const Table& t, const std::string& object) {
        std::vector<py::tuple> out;
        for (const auto& c : t.object(object).contacts) out.push_back(py::make_tuple(c.contact.x, c.contact.y));
        return out;
      }, py::arg("object"), "contact points of an object, body frame, m")
      .def(
          "curves",
          [](const std::shared_ptr<Table>& t, const std::string& object, py::handle contact_index,
             const std::string& class_key) {
            const size_t contact = index_of(contact_index, "contact");
            Curves c;
            const BoundCurves& b = t->curves(object, contact, class_key);
            c.curves = std::shared_ptr<const BoundCurves>(t, &b);
            const ContactEntry& e = t->object(object).contacts[contact];
            c.rho = e.rho;
            c.contact = e.contact;
            c.cop = e.cop;
            return c;
          },
          py::arg("object"), py::arg("contact"), py::arg("class_key"),
          "class_key as in the table ('fraction_0.5') or as the CLI spells it ('fraction:0.5')")
      .def_property_readonly("class_keys", &Table::class_keys, "the table's classes, as tables key them")
      .def_property_readonly("path", &Table::path, "the file the table was loaded from")
      .def_property_readonly("schema", [](const Table& t) { return py::make_tuple(t.schema_major(), t.schema_minor()); },
                             "(major, minor) schema version of the file (tables/SCHEMA.md)")
      .def_property_readonly("git_commit", &Table::git_commit, "the commit of the binaries that wrote the table")
      .def_property_readonly("config_name", &Table::config_name, "name of the config the table was built from")
      .def("__repr__", [](const Table& t) { return "<pullbounds.Table '" + t.path() + "'>"; });

  bind_propagation_and_plan(m);
}

}  // namespace pullbounds::python
