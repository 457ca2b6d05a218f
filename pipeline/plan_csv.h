#pragma once
// The plan file pullbounds-plan writes (-o PLAN.csv, a stable interface) and
// pullbounds-simulate --plan reads: a header, then one row per step,
//   i,d,phi,x,y,u_pred,l_pred,lower,upper,object,contact,class
// (m, rad; row 0 the start, d = 0; rows i >= 1 the control of step i and the
// state after it; lower/upper the guaranteed theta bounds; the last three
// columns name what was planned, the same on every row).

#include "pullbounds/path.h"

#include <string>
#include <vector>

namespace pullbounds::cli {

inline constexpr const char* kPlanCsvHeader = "i,d,phi,x,y,u_pred,l_pred,lower,upper,object,contact,class";

struct PlanCsv {
  std::string object, class_key;
  long contact = 0;
  double x0 = 0, y0 = 0;             // the start contact, world, m
  double lower0 = 0, upper0 = 0;     // the start theta bounds, rad
  std::vector<Segment> path;         // the controls of rows 1..N
  std::vector<double> lower, upper;  // guaranteed theta bounds of rows 0..N, rad
};

// Throws std::runtime_error "FILE:LINE: rule" on a file that is not one
// (wrong header, column count, numbering, non-numbers, mixed names, a
// segment breaking PathLimits, at most PathLimits::kMaxSegments rows).
PlanCsv read_plan_csv(const std::string& path);

}  // namespace pullbounds::cli
