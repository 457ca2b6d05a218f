#include "fit/fit_options.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pullbounds::fit {

std::vector<std::string> FitOptions::validate() const {
  std::vector<std::string> out;
  char v[40];
  std::snprintf(v, sizeof v, "%.9g", tolerance);
  if (!(tolerance > 0.0 && std::isfinite(tolerance)))
    out.push_back(std::string("FitOptions::tolerance = ") + v + ": must be > 0 rad/m");
  if (min_order < 0 || min_order > 200)
    out.push_back("FitOptions::min_order = " + std::to_string(min_order) + ": must be in 0..200");
  if (max_order < 0 || max_order > 200)
    out.push_back("FitOptions::max_order = " + std::to_string(max_order) + ": must be in 0..200");
  if (min_order > max_order)
    out.push_back("FitOptions::min_order = " + std::to_string(min_order) + ": must be <= max_order (" +
                  std::to_string(max_order) + ")");
  if (check_factor < 1 || check_factor > 64)
    out.push_back("FitOptions::check_factor = " + std::to_string(check_factor) + ": must be in 1..64");
  std::snprintf(v, sizeof v, "%.9g", equilibrium_weight);
  if (!(equilibrium_weight >= 0.0 && equilibrium_weight <= 100.0))
    out.push_back(std::string("FitOptions::equilibrium_weight = ") + v + ": must be in [0, 100]");
  return out;
}

}  // namespace pullbounds::fit
