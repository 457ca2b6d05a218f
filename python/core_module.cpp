// The extension `pullbounds._core` of the Python package `pullbounds` (python/pullbounds/): the runtime (tables, bound
// propagation, planning) and online bounds for new objects. C++ exceptions
// reach Python with the same message: TableError -> pullbounds.TableError (a
// RuntimeError), EmptyClassError -> pullbounds.EmptyClassError (a
// ValueError), std::invalid_argument -> ValueError, std::runtime_error ->
// RuntimeError.
#include "bindings.h"

#include "pullbounds/build_info.h"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = R"(pullbounds: guaranteed bounds on how fast a pulled object rotates.

Units everywhere: metres, radians; omega in radians per metre of contact
travel, counter-clockwise positive (docs/theory.md §2). See docs/python.md.)";
  m.attr("__version__") = pullbounds::version_string();
  m.attr("git_commit") = pullbounds::git_commit();
  auto& table_error = py::register_exception<pullbounds::TableError>(m, "TableError", PyExc_RuntimeError);
  table_error.attr("__doc__") = "a table that fails a loader check (tables/SCHEMA.md); the message names the file and rule";
  auto& empty_class = py::register_exception<pullbounds::EmptyClassError>(m, "EmptyClassError", PyExc_ValueError);
  empty_class.attr("__doc__") = "the class has no distribution with this CoP at this contact (docs/theory.md §3)";
  pullbounds::python::bind_table(m);
  pullbounds::python::bind_object(m);
}
