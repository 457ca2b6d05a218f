#pragma once
// Options of the Fourier fits (docs/theory.md §6), validated like every Options struct:
// validate() lists every broken rule as "FitOptions::field = value: rule".
// Configs fill them from their `fit:` key (configs/README.md).

#include "pullbounds/fit_method.h"

#include <string>
#include <vector>

namespace pullbounds::fit {

// The runtime's enums (pullbounds/fit_method.h), one type from the config to
// the table reader. Dominates::Outer: the sweep also computes the outer cells
// of the continuous object (configs/README.md, docs/theory.md §9-§10).
using pullbounds::Dominates;
using pullbounds::FitMethod;
using pullbounds::parse_dominates;
using pullbounds::parse_fit_method;
using pullbounds::to_string;

struct FitOptions {
  FitMethod method = FitMethod::Conservative;
  double tolerance = 0.02;   // worst |fit - sample| allowed, rad/m; K grows until met
  int min_order = 2;
  int max_order = 30;
  int check_factor = 4;      // check grid is this many times denser than the samples
  // Conservative fits: weight of the relative error for |rho| <= pi/2 in the
  // least-squares objective (0: plain least squares on the samples). Near
  // the equilibrium the bounds are small and a plain fit's absolute error
  // there is a large relative one: it is what sets the distance to
  // convergence and the planner's final widths. In [0, 100].
  double equilibrium_weight = 0.1;
  Dominates dominate = Dominates::InnerCells;
  std::vector<std::string> validate() const;  // empty: valid
};

}  // namespace pullbounds::fit
