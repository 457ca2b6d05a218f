#pragma once
// The paper's Table I from bound tables: the distance to convergence
// (convergence_distance.h) of every configuration (object, contact) of a
// family, for every class and both bounds, once from the sampled curves
// (linear interpolation of the table's rho samples), once from the
// Fourier fits and once from the certified curves (min of fit and cell
// envelope, as the propagation integrates them: pullbounds/linear_bound.h); mean and sample
// standard deviation per family, class and bound. Configurations whose class is empty (docs/theory.md §3) are excluded from the
// cell and counted (`excluded`); configurations whose bound never brings rho
// down to 1 degree are counted as `not_converged` and excluded too.

#include "experiments/convergence_distance.h"
#include "pullbounds/table.h"

#include <string>
#include <vector>

namespace pullbounds::experiments {

// Rows follow Table1::families (reorder it to change the row order).
// Family of an object: its name without a trailing "_<digits>" (bipod_07 ->
// bipod) for counted objects; otherwise `table_family` (e.g. "MIT").
std::string family_of(const std::string& object_name, const std::string& table_family);

struct ConfigurationDistance {
  std::string family, object, class_key, bound;  // bound: "upper" | "lower"
  int contact = 0;
  bool feasible = true;
  ConvergenceDistance samples, fourier, certified;
  // |fourier - samples| / samples when both converged; +inf when only one did.
  double relative_difference = 0;
  bool flagged = false;  // relative_difference > flag_threshold
  // The same for the certified curves.
  double relative_difference_certified = 0;
  bool flagged_certified = false;
};

struct Table1Cell {
  std::string family, class_key, bound;
  double mean = 0, std = 0;               // sampled curves, m
  double mean_fourier = 0, std_fourier = 0;  // Fourier fits, m
  double mean_certified = 0, std_certified = 0;  // certified curves (min of fit and cells), m
  int n = 0;             // configurations in the mean
  int excluded = 0;      // class empty for the configuration
  int not_converged = 0; // sampled bound never reaches 1 degree
  int flagged = 0;       // fits and samples differ by more than the threshold
  int flagged_certified = 0;  // certified curves and samples differ by more than the threshold
};

struct Table1 {
  std::vector<std::string> families;  // row order: first appearance
  std::vector<std::string> classes;   // column order: first table's classes
  std::vector<ConfigurationDistance> configurations;
  std::vector<Table1Cell> cells;      // families x classes x {upper, lower}
  double flag_threshold = 0.02;
};

struct TableSource {
  const Table* table = nullptr;
  std::string family;  // family label for objects without a counted suffix
};

// Evaluates every configuration (OpenMP over configurations; deterministic).
Table1 compute_table1(const std::vector<TableSource>& sources, const ConvergenceOptions& options = {},
                      double flag_threshold = 0.02);

std::string table1_markdown(const Table1& t);
std::string table1_csv(const Table1& t);          // family,class,bound,mean,std,n,... (contract columns first)
std::string configurations_csv(const Table1& t);  // one row per configuration, class and bound

}  // namespace pullbounds::experiments
