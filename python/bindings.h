#pragma once
// Shared pieces of the Python module `pullbounds` (pybind11). Conventions as
// in the C++ API: metres, radians, omega in rad per metre of contact travel.

#include "pullbounds/planner.h"
#include "pullbounds/propagation.h"
#include "pullbounds/table.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pullbounds::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// One (contact, class) of a table or of an in-memory fit, kept alive by a
// shared owner (the Table, or the curves themselves).
struct Curves {
  std::shared_ptr<const BoundCurves> curves;
  std::vector<double> rho;     // the sample grid, rad
  Point2 contact, cop;         // body frame, m
  mutable std::shared_ptr<const BoundPropagator> propagator;  // built on first propagate()
  const BoundPropagator& get_propagator() const;
};

// rho as a Python float / int or any array-like of numbers; evaluates f on
// every element and returns a float or an ndarray of rho's shape.
template <class F>
py::object map_rho(py::handle rho, const char* what, F&& f);

// A numeric array-like (a number, nested lists or tuples of numbers, a
// numeric ndarray) as doubles, every value finite. Refuses strings, bytes and
// booleans anywhere with TypeError naming `what` (numpy alone would parse
// '0.5' and take True as 1), a non-finite value with ValueError: the same
// finite-number rule as the CLI.
Array numeric_array(py::handle value, const char* what);
// A non-negative integer index (Python int or numpy integer; not a bool).
size_t index_of(py::handle value, const char* what);
// A path with no NUL byte (a C string would end there).
std::string path_of_text(const std::string& path, const char* what);

// An (n, 2) array-like of points; throws ValueError naming `what`.
std::vector<std::array<double, 2>> points_of(py::handle value, const char* what);
// Exactly `n` numbers (a tuple, list or array); throws ValueError naming `what`.
std::vector<double> numbers_of(py::handle value, size_t n, const char* what);

// What pullbounds.plan returns: the chosen contact's plan and guarantee.
struct PlanResult {
  std::string status, message, dubins_word, ddp_status;
  std::optional<int> contact;
  Array controls, predicted;
  double cost = std::nan(""), predicted_cost = std::nan(""), planning_ms = 0, theta_target = std::nan("");
  int contacts_planned = 0;
  std::string method, clearance;  // "ddp", "sst", "sst+ddp"; the clearance verdict
  double goal_deviation_deg = std::nan("");
  py::list footprints;  // per segment: list of (hull (n, 2), radius)
};
// Plans with `planner` from start to goal (object poses) in the workspace
// ((W, H) or None), the GIL released while it runs.
// obstacles: None or a list of (n, 2) arrays (world, m); with any, plans
// through pullbounds::clutter::plan_in_clutter.
PlanResult run_plan(const PullPlanner& planner, py::handle start, py::handle goal, py::object workspace,
                    const PlannerOptions& options, py::object obstacles = py::none(), double finger_radius = 0.0);
// The planner options from Python's keyword arguments (validated by the planner).
PlannerOptions planner_options(int steps, double d_max, std::optional<std::vector<double>> turning_radii,
                               std::optional<py::object> weights, std::optional<py::object> delta,
                               std::optional<double> lambda, int threads);

void bind_table(py::module_& m);
void bind_object(py::module_& m);

// ---- template implementation ----
template <class F>
py::object map_rho(py::handle rho, const char* what, F&& f) {
  Array a = numeric_array(rho, what);
  if (a.ndim() == 0) return py::float_(f(*a.data()));
  Array out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
  const double* in = a.data();
  double* o = out.mutable_data();
  const py::ssize_t n = a.size();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) o[i] = f(in[i]);
  }
  return std::move(out);
}

}  // namespace pullbounds::python
