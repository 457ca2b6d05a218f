#include "sweep/sweep_summary.h"

#include <ostream>

namespace pullbounds::sweep {

SweepSummary summarize(const SweepResult& r) {
  SweepSummary s;
  s.rho = r.rho_dense.size();
  for (const TaskResult& t : r.tasks) {
    if (!t.done) continue;
    ++s.tasks;
    if (!t.status.empty() && t.status[0] == BoundStatus::InfeasibleClass) ++s.empty_classes;
    s.evaluations += t.evaluations;
    s.cover_lps += t.cover_lps;
    s.point_unproven += t.unproven;
    s.unproven += t.unproven + t.cell_unproven;
    s.cell_cover_lps += t.cell_cover_lps;
    s.mirrored_rho += t.mirrored_rho;
    const size_t solved = t.status.size() - static_cast<size_t>(t.mirrored_rho);
    for (size_t j = 0; j < solved; ++j) s.bound_ends += t.status[j] == BoundStatus::Ok ? 2 : 0;
  }
  return s;
}

std::string SweepSummary::BriefReport() const {
  const auto per_end = [this](long n) {
    return std::to_string(bound_ends ? static_cast<double>(n) / static_cast<double>(bound_ends) : 0.0).substr(0, 4);
  };
  return std::to_string(tasks) + " tasks (" + std::to_string(empty_classes) + " infeasible classes) x " +
         std::to_string(rho) + " rho (" + std::to_string(mirrored_rho) + " mirrored by the half turn), " +
         per_end(evaluations) + " LP evaluations and " + per_end(cover_lps) +
         " covering LPs per bound end solved (cells: " + std::to_string(cell_cover_lps) + " covering LPs), " +
         std::to_string(unproven) + " unproven";
}

std::ostream& operator<<(std::ostream& os, const SweepSummary& s) { return os << s.BriefReport(); }

}  // namespace pullbounds::sweep
