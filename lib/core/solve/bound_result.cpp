#include "solve/bound_result.h"

#include <stdexcept>

namespace pullbounds::solve {

const char* to_string(SolverMethod method) {
  return method == SolverMethod::Reference ? "reference" : "fast";
}

SolverMethod parse_solver_method(const std::string& text) {
  if (text == "reference") return SolverMethod::Reference;
  if (text == "fast") return SolverMethod::Fast;
  throw std::invalid_argument("'" + text + "': solver must be reference or fast");
}

}  // namespace pullbounds::solve
