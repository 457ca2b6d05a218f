#pragma once
// The JSON lines the stage binaries print (stable interfaces: the keys and
// their order are what other tools read; docs/cli.md). A JsonObject appends
// "key": value pairs in the order given; to_json of a bound query and of a
// plan build the two lines pullbounds-query and pullbounds-plan print, so
// that the mains only parse their arguments and call the library.
// Numbers use cli::json_number (shortest round trip at `significant`
// digits; non-finite as null).

#include "mechanics/bound_class.h"
#include "mechanics/support_set.h"
#include "outer/outer_solver.h"
#include "pullbounds/planner.h"
#include "solve/bound_result.h"

#include <optional>
#include <string>

namespace pullbounds::cli {

class JsonObject {
 public:
  explicit JsonObject(int significant = 17) : significant_(significant) {}
  JsonObject& number(const std::string& key, double value);
  JsonObject& number_or_null(const std::string& key, bool present, double value);
  JsonObject& integer(const std::string& key, long long value);
  JsonObject& boolean(const std::string& key, bool value);
  JsonObject& string(const std::string& key, const std::string& value);
  JsonObject& point(const std::string& key, double x, double y);  // [x, y]
  JsonObject& raw(const std::string& key, const std::string& json);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string num(double v) const;
  std::string body_;
  int significant_;
};

// One line of pullbounds-query: what was asked, the bound and how it was
// found (rad/m, m, s).
struct BoundQuery {
  std::string object;
  long contact_index = -1;  // -1: a point given by coordinates (null)
  mechanics::BoundClass bound_class;
  double rho = 0;           // rad, as given
  solve::SolverMethod method = solve::SolverMethod::Fast;
  double tolerance = 0;     // rad/m
  double seconds = 0;
};
// The continuous object's bound beside it (pullbounds-query --outer).
struct OuterQuery {
  solve::OuterResult result;
  size_t cells = 0;
  double grid_spacing = 0;  // m
  double tolerance = 0;     // rad/m
  double seconds = 0;
};
std::string to_json(const BoundQuery& query, const mechanics::SupportSet& set, const solve::BoundResult& result,
                    const std::optional<OuterQuery>& outer = std::nullopt);

// The line of pullbounds-plan for a plan towards `goal` (m, rad; the final
// width in degrees).
std::string to_json(const Plan& plan, const std::string& object, const std::string& class_key, const ObjectPose& goal);

}  // namespace pullbounds::cli
