#pragma once
// What a sweep did, in figures and in one line (as Ceres' Summary::BriefReport):
// what pullbounds-sweep prints when it is done.

#include "sweep/sweep.h"

#include <iosfwd>
#include <string>

namespace pullbounds::sweep {

struct SweepSummary {
  size_t tasks = 0;          // tasks this shard ran
  size_t empty_classes = 0;  // of which the class is empty at the contact's CoP
  size_t rho = 0;            // dense rho per task
  long evaluations = 0;      // LP evaluations of the point solves
  long bound_ends = 0;       // point-solve ends (2 per solved rho)
  long cover_lps = 0;        // covering LPs of the point solves
  long cell_cover_lps = 0;   // covering LPs of the cells' node roots
  long unproven = 0;         // point solves and node roots whose covering hit its work limit
  long point_unproven = 0;   // of which point solves
  long mirrored_rho = 0;     // (task, rho) pairs mirrored by the half turn, not solved
  // "12 tasks (0 infeasible classes) x 161 rho (960 mirrored by the half
  // turn), 3.21 LP evaluations and 0.05 covering LPs per bound end solved
  // (cells: 120 covering LPs), 0 unproven".
  std::string BriefReport() const;
};
SweepSummary summarize(const SweepResult& result);
std::ostream& operator<<(std::ostream& os, const SweepSummary& s);

}  // namespace pullbounds::sweep
