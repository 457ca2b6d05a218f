#include "pullbounds/table_diff.h"

#include "pullbounds/table_schema.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pullbounds {
namespace {

struct Differ {
  double tol;
  size_t max_listed;
  TableDiffReport r;

  void structural(const std::string& where) {
    ++r.beyond_count;
    r.max_delta = std::numeric_limits<double>::infinity();
    if (r.beyond.size() < max_listed)
      r.beyond.push_back({where, NAN, NAN, std::numeric_limits<double>::infinity()});
  }
  void value(const std::string& where, double a, double b) {
    ++r.compared;
    const double d = std::abs(a - b);
    r.max_delta = std::max(r.max_delta, d);
    if (d > tol) {
      ++r.beyond_count;
      if (r.beyond.size() < max_listed) r.beyond.push_back({where, a, b, d});
    }
  }
  void series(const std::string& where, const std::vector<double>& a, const std::vector<double>& b,
              const std::vector<double>* rho) {
    if (a.size() != b.size()) return structural(where + ": length " + std::to_string(a.size()) + " vs " + std::to_string(b.size()));
    for (size_t i = 0; i < a.size(); ++i) {
      char buf[64];
      if (rho) std::snprintf(buf, sizeof buf, "[%zu] (rho = %.4f)", i, (*rho)[i]);
      else std::snprintf(buf, sizeof buf, "[%zu]", i);
      value(where + buf, a[i], b[i]);
    }
  }
  // Certified cells as the runtime uses them: the bound of each cell,
  // c0 + c1 sin(rho), compared as a function. The cell grids may differ
  // (refinement): on the merged grid every piece lies in one cell of each
  // table, and both bounds are compared at the piece's ends and middle. A
  // cell certified in one table only is a structural difference.
  void cells(const std::string& where, const CellSet& a, const CellSet& b, BoundSide side) {
    const std::vector<double>& ra = a.rho;
    const std::vector<double>& rb = b.rho;
    if (ra.size() < 2 || rb.size() < 2) {
      if (ra.size() != rb.size()) structural(where + ": certified cells in one table only");
      return;
    }
    if (ra.front() != rb.front() || ra.back() != rb.back()) return structural(where + ": cell grids span different rho");
    std::vector<double> merged(ra);
    merged.insert(merged.end(), rb.begin(), rb.end());
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    size_t ia = 0, ib = 0;
    for (size_t m = 0; m + 1 < merged.size(); ++m) {
      const double lo = merged[m], hi = merged[m + 1];
      while (ia + 2 < ra.size() && ra[ia + 1] <= lo) ++ia;
      while (ib + 2 < rb.size() && rb[ib + 1] <= lo) ++ib;
      if (a.certified(ia) != b.certified(ib)) {
        structural(where + ": cell at rho " + std::to_string(lo) + " certified in one table only");
        continue;
      }
      if (!a.certified(ia)) continue;
      for (double r : {lo, 0.5 * (lo + hi), hi}) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "(rho = %.6f)", r);
        const double s = std::sin(r);
        value(where + buf, a.line_at(side, ia, s), b.line_at(side, ib, s));
      }
    }
  }
};

}  // namespace

TableDiffReport diff_tables(const Table& a, const Table& b, double tolerance, size_t max_listed) {
  Differ d{tolerance, max_listed, {}};
  for (const ObjectEntry& oa : a.objects()) {
    const ObjectEntry* ob = nullptr;
    for (const auto& o : b.objects())
      if (o.name == oa.name) ob = &o;
    if (!ob) {
      d.structural(oa.name + ": missing in " + b.path());
      continue;
    }
    if (oa.contacts.size() != ob->contacts.size()) {
      d.structural(oa.name + ": contact count differs");
      continue;
    }
    for (size_t k = 0; k < oa.contacts.size(); ++k) {
      const ContactEntry& ca = oa.contacts[k];
      const ContactEntry& cb = ob->contacts[k];
      const std::string base = oa.name + "/" + schema::contact_group(k);
      if (ca.rho != cb.rho) {
        d.structural(base + "/rho: sample grids differ");
        continue;
      }
      for (const BoundCurves& ka : ca.classes) {
        const BoundCurves* kb = nullptr;
        for (const auto& c : cb.classes)
          if (c.class_key == ka.class_key) kb = &c;
        const std::string where = base + "/" + ka.class_key;
        if (!kb) {
          d.structural(where + ": missing in " + b.path());
          continue;
        }
        if (ka.feasible != kb->feasible) {
          d.structural(where + ": feasible in one table only");
          continue;
        }
        if (ka.dominates != kb->dominates) {
          d.structural(where + ": the fits dominate " + to_string(ka.dominates) + " in one table, " +
                       to_string(kb->dominates) + " in the other");
          continue;
        }
        if (ka.outer_cells.rho != kb->outer_cells.rho) {
          d.structural(where + "/outer_rho_cells: outer cell grids differ");
          continue;
        }
        if (!ka.outer_cells.empty()) {
          d.series(where + "/outer_upper", ka.outer_cells.upper, kb->outer_cells.upper, nullptr);
          d.series(where + "/outer_lower", ka.outer_cells.lower, kb->outer_cells.lower, nullptr);
        }
        d.cells(where + "/cell_upper", ka.cells, kb->cells, BoundSide::Upper);
        d.cells(where + "/cell_lower", ka.cells, kb->cells, BoundSide::Lower);
        d.series(where + "/omega_lo", ka.omega_lo, kb->omega_lo, &ca.rho);
        d.series(where + "/omega_hi", ka.omega_hi, kb->omega_hi, &ca.rho);
        if (ka.feasible) {
          // Fits compared as functions on the sample grid.
          std::vector<double> ua, ub, la, lb;
          for (double r : ca.rho) {
            ua.push_back(ka.upper.value(r));
            ub.push_back(kb->upper.value(r));
            la.push_back(ka.lower.value(r));
            lb.push_back(kb->lower.value(r));
          }
          d.series(where + "/upper_fit", ua, ub, &ca.rho);
          d.series(where + "/lower_fit", la, lb, &ca.rho);
        }
      }
    }
  }
  for (const ObjectEntry& ob : b.objects()) {
    bool found = false;
    for (const auto& o : a.objects()) found |= o.name == ob.name;
    if (!found) d.structural(ob.name + ": missing in " + a.path());
  }
  return d.r;
}

}  // namespace pullbounds
