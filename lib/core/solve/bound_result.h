#pragma once
// Result of one bound computation: Omega = [omega_lo, omega_hi] in radians per
// metre of contact travel (docs/theory.md §2), counter-clockwise positive.

#include "pullbounds/cell_set.h"

#include <string>

namespace pullbounds::solve {

// Ok: omega_lo <= omega_hi are valid; InfeasibleClass: no distribution of the
// class has the requested CoP (docs/theory.md §3); Failed: a numerical failure
// (message says why), never silent. The runtime's enum (pullbounds/cell_set.h),
// one type from the solvers to the table codec.
using pullbounds::BoundStatus;
using pullbounds::to_string;

struct BoundResult {
  BoundStatus status = BoundStatus::Ok;
  double omega_lo = 0.0;  // rad/m
  double omega_hi = 0.0;  // rad/m
  int evaluations = 0;    // moment-function evaluations (LP solves or hull tests), both ends
  int coarse_evaluations = 0;  // LP solves on the coarse start's subsample (fast solver), both ends
  // COR-piece scans settled by a weak-duality bound instead of an LP solve
  // (fast solver, both levels; not counted in the two above).
  int certified_scans = 0;
  // The covering proof beyond each end (omega_cover.h): its LP solves and the
  // intervals it settled by duals at hand, both ends; how many times it found
  // a feasible omega beyond the root search's end and moved the end out.
  int cover_lps = 0;
  int cover_certified = 0;
  int cover_moves = 0;
  // False when an end could not be proven within the covering's work limit
  // and is the bisector bracket's end instead (valid, but loose); true also
  // when the covering is switched off (FastOptions::cover, ReferenceOptions::cover).
  bool proven = true;
  std::string message;    // empty when Ok
  bool usable() const { return status == BoundStatus::Ok; }
};

enum class SolverMethod { Reference, Fast };
const char* to_string(SolverMethod method);
SolverMethod parse_solver_method(const std::string& text);  // throws std::invalid_argument

}  // namespace pullbounds::solve
