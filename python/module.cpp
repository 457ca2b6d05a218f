// The Python module `pullbounds`: the runtime (tables, bound
// propagation, planning) and online bounds for new objects. C++ exceptions
// reach Python with the same message: TableError -> pullbounds.TableError (a
// RuntimeError), EmptyClassError -> pullbounds.EmptyClassError (a
// ValueError), std::invalid_argument -> ValueError, std::runtime_error ->
// RuntimeError.
#include "bindings.h"

#include "pullbounds/build_info.h"

PYBIND11_MODULE(pullbounds, m) {
  namespace py = pybind11;
  m.doc() = R"(pullbounds: guaranteed bounds on how fast a pulled object rotates.

Units everywhere: metres, radians; omega in radians per metre of contact
travel, counter-clockwise positive (docs/theory.md §2). See README.md, "Python".)";
  m.attr("__version__") = pullbounds::version_string();
  m.attr("git_commit") = pullbounds::git_commit();
  py::register_exception<pullbounds::TableError>(m, "TableError", PyExc_RuntimeError);
  py::register_exception<pullbounds::EmptyClassError>(m, "EmptyClassError", PyExc_ValueError);
  pullbounds::python::bind_table(m);
  pullbounds::python::bind_object(m);
}
