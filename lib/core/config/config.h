#pragma once
// A pullbounds config, parsed and validated: every object resolved to its
// outline, contacts and CoPs (body frame, metres) before any work starts.
// See configs/README.md for the YAML keys.
//
// Bad input throws ConfigError whose what() is one line:
//   FILE:LINE: key.path = value: what is wrong

#include "geometry/polygon.h"
#include "fit/fit_options.h"
#include "mechanics/bound_class.h"
#include "mechanics/support_set.h"
#include "solve/bound_result.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace pullbounds::config {

using geometry::Region;
using geometry::Vec2;

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CopRule { Centroid, Point, PressPull };
const char* to_string(CopRule rule);

struct ObjectSpec {
  std::string name;
  std::string outline_type;   // polygon, csv, rectangle, ellipse, regular_polygon, npod
  Region outline;             // body frame, counter-clockwise
  double grid_spacing = 0.0;  // h, metres
  CopRule cop_rule = CopRule::Centroid;
  double press_pull_weight = 0.0;  // w for PressPull
  std::vector<Vec2> contacts;      // body frame
  std::vector<Vec2> cops;          // one per contact
  // The grid + outline support points (geometry::discretize_support), computed
  // once by the config reader for the outline and grid spacing it read: it
  // needs their exact count for its limits and the class rule (f N >= 1).
  // model::build_model takes them while outline and grid_spacing are still
  // those (support_outline, support_grid_spacing); a spec edited after
  // reading (a coarser grid, another outline) is discretised again.
  std::vector<Vec2> support;
  Region support_outline;
  double support_grid_spacing = 0.0;
  mechanics::PeshkinDisc peshkin;
  int config_line = 0;             // where the object is defined (for messages)
};

// Fit options live with the fitter (fit/fit_options.h); configs carry them.
using fit::FitMethod;
using fit::FitOptions;
using fit::parse_fit_method;
using fit::to_string;

struct SolverOptions {
  solve::SolverMethod method = solve::SolverMethod::Fast;
  double tolerance = 1e-10;  // rad/m, per bound end
  // Solve and certify only rho in [-pi, 0] and mirror the rest by the half
  // turn (sweep/half_turn.h) where the grid allows it; false solves every rho.
  bool half_turn = true;
};

struct Config {
  std::string path;          // as given
  std::string name;          // table name
  std::string text;          // the full YAML text, stored in tables
  std::vector<ObjectSpec> objects;
  std::vector<double> rho;   // radians, increasing
  std::vector<mechanics::BoundClass> classes;
  SolverOptions solver;
  FitOptions fit;

  const ObjectSpec* find_object(const std::string& name) const;
};

// At most this many bytes are read from a config file.
inline constexpr size_t kMaxConfigBytes = size_t{16} << 20;
Config load_config(const std::string& path);
// `path` is used for messages and to resolve relative CSV paths.
Config parse_config(const std::string& text, const std::string& path);

// Advice on a valid config, one line each as "PATH:LINE: objects 'NAME'
// contact K: ...": every contact whose CoP is closer to it than the object's
// grid spacing (mechanics/near_contact.h). Stages print them as warnings.
std::vector<std::string> advisories(const Config& config, const std::string& path);

}  // namespace pullbounds::config
