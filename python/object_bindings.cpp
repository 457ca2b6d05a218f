// pullbounds.Object: online bounds for a new object (lib/core/online).
#include "bindings.h"

#include "online/online_object.h"
#include "online/save_table.h"

#include <pybind11/stl.h>

#include <cmath>

namespace pullbounds::python {
namespace {

using online::Vec2;

std::vector<std::vector<Vec2>> outline_of(py::handle outline) {
  std::vector<py::object> polygons;
  Array a = Array::ensure(outline);
  if (!a) PyErr_Clear();
  if (a && a.ndim() == 2) {
    polygons.push_back(py::reinterpret_borrow<py::object>(outline));
  } else if (a && a.ndim() == 3) {
    for (py::ssize_t i = 0; i < a.shape(0); ++i) polygons.push_back(a[py::int_(i)]);
  } else if (py::isinstance<py::sequence>(outline) && !py::isinstance<py::str>(outline)) {
    for (py::handle p : outline) polygons.push_back(py::reinterpret_borrow<py::object>(p));
  } else {
    throw py::value_error("outline: expected an (n, 2) array of vertices (m) or a list of them");
  }
  if (polygons.empty()) throw py::value_error("outline: give at least one polygon");
  std::vector<std::vector<Vec2>> out;
  for (size_t i = 0; i < polygons.size(); ++i) {
    const std::string what = "outline[" + std::to_string(i) + "]";
    out.emplace_back();
    for (const auto& v : points_of(polygons[i], what.c_str())) out.back().emplace_back(v[0], v[1]);
  }
  return out;
}

online::CopChoice cop_of(py::handle cop) {
  if (py::isinstance<py::str>(cop)) {
    if (py::cast<std::string>(cop) != "centroid")
      throw py::value_error("cop: expected 'centroid', an (x, y) point or ('press_pull', w)");
    return online::CopChoice::centroid();
  }
  if (py::isinstance<py::sequence>(cop) && py::len(cop) == 2 && py::isinstance<py::str>(cop[py::int_(0)])) {
    if (py::cast<std::string>(cop[py::int_(0)]) != "press_pull")
      throw py::value_error("cop: expected 'centroid', an (x, y) point or ('press_pull', w)");
    return online::CopChoice::press_pull(numbers_of(py::make_tuple(cop[py::int_(1)]), 1, "cop press_pull weight")[0]);
  }
  const auto p = numbers_of(cop, 2, "cop (x, y)");
  return online::CopChoice::at(Vec2(p[0], p[1]));
}

Vec2 contact_of(py::handle c) {
  const auto p = numbers_of(c, 2, "contact (x, y)");
  return {p[0], p[1]};
}

mechanics::BoundClass class_of(const std::string& cls) { return mechanics::parse_bound_class(cls); }

std::vector<double> rho_values(py::handle rho, bool& scalar, std::vector<py::ssize_t>& shape) {
  Array a = numeric_array(rho, "rho");
  scalar = a.ndim() == 0;
  shape.assign(a.shape(), a.shape() + a.ndim());
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::object shaped(const std::vector<double>& v, bool scalar, const std::vector<py::ssize_t>& shape) {
  if (scalar) return py::float_(v.at(0));
  Array a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return std::move(a);
}

}  // namespace

namespace {
// The near-contact advice as a Python UserWarning (an exception when the
// warning filter turns warnings into errors).
void warn_near_contact(const online::Object& o, const Vec2& contact) {
  const std::string advice = o.advice(contact);
  if (!advice.empty() && PyErr_WarnEx(PyExc_UserWarning, advice.c_str(), 1) < 0) throw py::error_already_set();
}

// A query's contact and class as Python gives them, checked, with the
// near-contact advice issued.
struct ContactQuery {
  Vec2 contact;
  mechanics::BoundClass bound_class;
};
ContactQuery contact_query(const online::Object& o, py::handle contact, const std::string& cls) {
  ContactQuery q{contact_of(contact), class_of(cls)};
  warn_near_contact(o, q.contact);
  return q;
}
}  // namespace

namespace {

// The Object class's bounds, curves and tables.
void bind_object_bounds(py::class_<online::Object>& object) {
  object
      .def(
          "bounds",
          [](const online::Object& o, py::handle contact, py::handle rho, const std::string& cls, int threads,
             double tolerance) {
            bool scalar = false;
            std::vector<py::ssize_t> shape;
            const std::vector<double> values = rho_values(rho, scalar, shape);
            const auto [c, bc] = contact_query(o, contact, cls);
            online::CurveOptions co;
            co.threads = threads;
            co.tolerance = tolerance;
            online::CurveBounds b;
            {
              py::gil_scoped_release release;
              b = o.bounds(c, values, bc, co);
            }
            return py::make_tuple(shaped(b.omega_lo, scalar, shape), shaped(b.omega_hi, scalar, shape));
          },
          py::arg("contact"), py::arg("rho"), py::arg("cls") = "exact", py::kw_only(), py::arg("threads") = 0,
          py::arg("tolerance") = 1e-10,
          R"((omega_lo, omega_hi) at every rho: the exact bounds over the class for
the support points (rad/m, CCW positive), NaN where the class is empty.
contact: (x, y) body frame, m, on or inside the outline; rho: rad, a float
or an array of any shape (floats in, floats out); cls as the CLI spells it:
"exact", "fraction:0.5", "peshkin". Uses all cores (threads=0); results do
not depend on the thread count.)")
      .def(
          "curves",
          [](const online::Object& o, py::handle contact, const std::string& cls, size_t samples, int threads) {
            const auto [c, bc] = contact_query(o, contact, cls);
            online::FitRequest r;
            r.samples = samples;
            r.threads = threads;
            Curves out;
            {
              py::gil_scoped_release release;
              out.curves = std::make_shared<const BoundCurves>(online::fit_curves(o, c, bc, r));
            }
            out.rho = online::uniform_rho(samples);
            const Vec2 cop = o.cop(c);
            out.contact = {c.x(), c.y()};
            out.cop = {cop.x(), cop.y()};
            return out;
          },
          py::arg("contact"), py::arg("cls") = "exact", py::kw_only(), py::arg("samples") = 201,
          py::arg("threads") = 0,
          R"(Samples, certified cells and conservative fits in memory, as a table
holds them (a Curves, for propagate): what pullbounds-sweep + pullbounds-fit
would write for this contact and class. Certifying costs seconds, not ms.)")
      .def(
          "save_table",
          [](const online::Object& o, const std::string& path, py::handle contacts, const std::vector<std::string>& classes,
             size_t samples, const std::string& name, int check_factor, double fit_tolerance, int max_order,
             int threads) {
            const std::string file = path_of_text(path, "path");
            std::vector<Vec2> points;
            for (const auto& p : points_of(contacts, "contacts")) points.emplace_back(p[0], p[1]);
            std::vector<mechanics::BoundClass> cls;
            for (const auto& c : classes) cls.push_back(class_of(c));
            for (const auto& c : points) warn_near_contact(o, c);
            online::SaveTableRequest r;
            r.name = name;
            r.samples = samples;
            r.check_factor = check_factor;
            r.fit_tolerance = fit_tolerance;
            r.max_order = max_order;
            r.threads = threads;
            fit::FitSummary t;
            {
              py::gil_scoped_release release;
              t = online::save_table(o, file, points, cls, r);
            }
            py::dict d;
            d["path"] = file;
            d["curves"] = t.curves;
            d["infeasible_curves"] = t.infeasible_curves;
            d["over_tolerance"] = t.over_tolerance;
            d["max_order_used"] = t.max_order_used;
            return d;
          },
          py::arg("path"), py::arg("contacts"), py::arg("classes") = std::vector<std::string>{"exact"}, py::kw_only(),
          py::arg("samples") = 201, py::arg("name") = "object", py::arg("check_factor") = 4,
          py::arg("fit_tolerance") = 0.02, py::arg("max_order") = 30, py::arg("threads") = 0,
          R"(Writes a certified table of this object (tables/SCHEMA.md) to path, as
pullbounds-sweep + pullbounds-fit would for a config holding it: contacts
are body-frame points (m), classes as the CLI spells them ("exact",
"fraction:0.5", "peshkin"), samples rho on [-pi, pi] (odd), name the object's
name in the table (one word). The table embeds that config, so
pullbounds-verify (also --recompute) and every loader accept it like any
other. One outline polygon only. Takes seconds to minutes (every cell is
certified); returns a dict: path, curves, infeasible_curves (empty classes),
over_tolerance (fits looser than fit_tolerance, still proven safe),
max_order_used.)");
}

// plan() for an Object (pullbounds._plan_object, wrapped by pullbounds.plan).
void bind_plan_object(py::module_& m) {
  m.def(
      "_plan_object",
      [](const online::Object& o, py::handle start, py::handle goal, py::object workspace, py::handle contacts,
         const std::string& class_key, size_t samples, int steps, double d_max,
         std::optional<std::vector<double>> turning_radii, std::optional<py::object> weights,
         std::optional<py::object> delta, std::optional<double> lambda, int threads) {
        std::vector<Vec2> points;
        for (const auto& p : points_of(contacts, "contacts")) points.emplace_back(p[0], p[1]);
        const mechanics::BoundClass bc = class_of(class_key);
        for (const auto& c : points) warn_near_contact(o, c);
        const PlannerOptions opts = planner_options(steps, d_max, turning_radii, weights, delta, lambda, threads);
        online::FitRequest r;
        r.samples = samples;
        r.threads = threads;
        ObjectEntry entry;
        {
          py::gil_scoped_release release;
          entry = online::table_entry(o, "object", points, {bc}, r);
        }
        const PullPlanner planner(std::move(entry), bc.key());
        return run_plan(planner, start, goal, workspace, opts);
      },
      py::arg("object"), py::arg("start"), py::arg("goal"), py::arg("workspace") = py::none(), py::kw_only(),
      py::arg("contacts"), py::arg("class_key") = "exact", py::arg("samples") = 201, py::arg("steps") = 100,
      py::arg("d_max") = 0.01, py::arg("turning_radii") = py::none(), py::arg("weights") = py::none(),
      py::arg("delta") = py::none(), py::arg("lambda_") = py::none(), py::arg("threads") = 0,
      "plan() for an Object: bounds certified in memory at the given contact points (see pullbounds.plan)");
}

}  // namespace

void bind_object(py::module_& m) {
  py::class_<online::Object> object(m, "Object", R"(A new object, for bounds without a config or a table.

Object(outline, grid_spacing=0.004, cop="centroid", peshkin_grid_spacing=0.005)
outline: an (n, 2) array of vertices (body frame, m; either orientation) or a
list of them (a support of several disjoint parts, e.g. the feet of a chair);
grid_spacing: the docs/theory.md §3 grid h (m); cop: "centroid" (the area centroid),
an (x, y) point (body frame, m), or ("press_pull", w) for
CoP = (1 - w) centroid + w contact. Rules as for config objects; a broken
one raises ValueError naming it.)");
  object
      .def(py::init([](py::handle outline, double grid_spacing, py::handle cop, double peshkin_grid_spacing) {
             online::ObjectOptions o;
             o.grid_spacing = grid_spacing;
             o.cop = cop_of(cop);
             o.peshkin.grid_spacing = peshkin_grid_spacing;
             return online::Object(outline_of(outline), o);
           }),
           py::arg("outline"), py::arg("grid_spacing") = 0.004, py::arg("cop") = "centroid",
           py::arg("peshkin_grid_spacing") = 0.005)
      .def(
          "support_points",
          [](const online::Object& o) {
            const auto& s = o.support_points();
            Array a({static_cast<py::ssize_t>(s.size()), py::ssize_t{2}});
            double* d = a.mutable_data();
            for (const Vec2& p : s) {
              *d++ = p.x();
              *d++ = p.y();
            }
            return a;
          },
          "(n, 2) support points (docs/theory.md §3 discretisation: grid inside, outline points), body frame, m")
      .def("cop", [](const online::Object& o, py::handle contact) {
             const Vec2 c = o.cop(contact_of(contact));
             return py::make_tuple(c.x(), c.y());
           }, py::arg("contact"), "the CoP for a contact, body frame, m")
      .def("advice", [](const online::Object& o, py::handle contact) { return o.advice(contact_of(contact)); },
           py::arg("contact"),
           "advice for a contact, '' when none: the CoP closer to the contact than the grid spacing gives correct "
           "but huge bounds (bounds() and curves() also issue it as a UserWarning)")
      .def_property_readonly("centroid", [](const online::Object& o) { return py::make_tuple(o.centroid().x(), o.centroid().y()); },
                             "the support region's area centroid, body frame, m");
  bind_object_bounds(object);
  bind_plan_object(m);
}

}  // namespace pullbounds::python
