#pragma once
// Bounds for a new object in milliseconds, without a config file or a table:
// an outline in, support points and bound curves out.
//
//   using namespace pullbounds;
//   online::Object box({{{-0.04, -0.03}, {0.04, -0.03}, {0.04, 0.03}, {-0.04, 0.03}}});
//   auto cls = mechanics::parse_bound_class("fraction:0.5");
//   online::CurveBounds b = box.bounds({0.04, 0.0}, online::uniform_rho(201), cls);
//
// Conventions (docs/theory.md §2): body frame, metres; rho in radians (the angle of the
// pull relative to the contact -> CoP direction); omega in radians per metre
// of contact travel, counter-clockwise positive.
//
// The object follows the same rules as a config object (docs/theory.md §3, configs/
// README.md): polygons simple, non-degenerate, within 100 m of the origin,
// grid spacing in [1e-5, 10] m, at most 200000 support points; the contact on
// or inside the outline; the CoP inside the support's convex hull and not at
// the contact. Breaking one throws std::invalid_argument naming the argument
// and the rule ("outline[1]: polygon is not simple ...").
//
// Work is spread over rho in fixed chunks of kRhoChunk consecutive values,
// each solved by its own FastSolver warm-started along the chunk, so the
// result is bit-identical at any thread count (it can differ from a table's
// sweep, which warm-starts along the whole grid, within the solver tolerance).
// Thread-safe: an Object is immutable after construction.

#include "geometry/polygon.h"
#include "mechanics/bound_class.h"
#include "mechanics/support_set.h"
#include "pullbounds/table.h"
#include "solve/bound_result.h"

#include <cstdint>
#include <vector>

namespace pullbounds::online {

using geometry::Vec2;

inline constexpr size_t kRhoChunk = 8;
// At most this many rho per call (the result holds a few doubles per rho).
inline constexpr size_t kMaxRho = 10000000;

// Where the centre of pressure is, for every contact (docs/theory.md §7 "press-pull").
struct CopChoice {
  enum class Rule { Centroid, Point, PressPull };
  Rule rule = Rule::Centroid;
  Vec2 point = Vec2::Zero();  // Rule::Point: body frame, m
  double weight = 0.0;        // Rule::PressPull: w in [0, 1); CoP = (1 - w) centroid + w contact
  static CopChoice centroid() { return {}; }
  static CopChoice at(const Vec2& p) { return {Rule::Point, p, 0.0}; }
  static CopChoice press_pull(double w) { return {Rule::PressPull, Vec2::Zero(), w}; }
};

struct ObjectOptions {
  double grid_spacing = 0.004;  // h, m (docs/theory.md §3 discretisation)
  CopChoice cop;
  mechanics::PeshkinDisc peshkin;  // the Peshkin class's disc (docs/theory.md §3, §8)
};

struct CurveOptions {
  int threads = 0;            // 0: all cores
  double tolerance = 1e-10;   // rad/m, per bound end (the returned interval is wider by at most this)
  // Also certify every interval between consecutive rho (docs/theory.md §9): needs rho
  // strictly increasing with steps < pi/2. Costs ~10-50x the point solves. The
  // cells' roots are solved to max(tolerance, cells::kCellRootTolerance = 1e-6
  // rad/m), on their outer side.
  bool certify = false;
};

struct CurveBounds {
  std::vector<double> rho;                 // rad, as given
  std::vector<double> omega_lo, omega_hi;  // rad/m; NaN where status is not Ok
  std::vector<solve::BoundStatus> status;  // InfeasibleClass: the class is empty at this CoP
  int n_points = 0;                        // support points of the class
  double mass_cap = 0;                     // U of the fraction class (inf otherwise)
  long evaluations = 0;                    // LP evaluations, all rho, both ends
  // certify = true: cells between consecutive rho (refined next to 0 and
  // +-pi), as in tables (pullbounds/cell_set.h).
  CellSet cells;
  bool feasible() const;  // every status is Ok
};

// n values evenly spaced on [-pi, pi], both ends included (a table's grid; n >= 2).
std::vector<double> uniform_rho(size_t n);

class Object {
 public:
  // outline: one or more disjoint polygons (either orientation; stored CCW).
  Object(const std::vector<std::vector<Vec2>>& outline, const ObjectOptions& options = {});

  const geometry::Region& outline() const { return outline_; }
  const std::vector<Vec2>& support_points() const { return support_; }
  const ObjectOptions& options() const { return options_; }
  Vec2 centroid() const { return centroid_; }

  // The CoP for a contact (checks the contact and CoP rules; throws std::invalid_argument).
  Vec2 cop(const Vec2& contact) const;
  // Advice for a contact (mechanics/near_contact.h), empty when there is
  // none: the CoP closer to the contact than the grid spacing gives correct
  // but huge bounds. Checks as cop() does.
  std::string advice(const Vec2& contact) const;
  // What the solvers take for (contact, class); checks as cop() does and the
  // fraction rule (f N >= 1).
  mechanics::SupportSet support_set(const Vec2& contact, const mechanics::BoundClass& bound_class) const;

  // omega_lo and omega_hi at every rho (|rho| <= 100 rad, any order) on all cores.
  CurveBounds bounds(const Vec2& contact, const std::vector<double>& rho, const mechanics::BoundClass& bound_class,
                     const CurveOptions& options = {}) const;

 private:
  geometry::Region outline_;
  std::vector<Vec2> support_;
  std::vector<Vec2> hull_;
  Vec2 centroid_ = Vec2::Zero();
  ObjectOptions options_;
};

// In-memory table entry: what Table::open would give for this (contact,
// class) after `pullbounds-fit`: samples at uniform_rho(samples), certified
// cells on the fit's check grid (samples refined check_factor times), and the
// conservative fits proven to dominate them (docs/theory.md §6, §9). What the runtime's
// BoundPropagator and PullPlanner take, so a table file is optional.
struct FitRequest {
  size_t samples = 201;  // rho samples on [-pi, pi], odd >= 5
  int check_factor = 4;  // cells on a grid this much denser (1..16)
  double fit_tolerance = 0.02;  // rad/m, as configs' fit.tolerance
  int max_order = 30;
  int threads = 0;
  double tolerance = 1e-10;  // solver, rad/m
};
// Throws std::runtime_error when a fit cannot be proven safe (never returns
// an unproven fit). An empty class gives feasible = false and no fits.
BoundCurves fit_curves(const Object& object, const Vec2& contact, const mechanics::BoundClass& bound_class,
                       const FitRequest& request = {});
// A whole table entry for several contacts and classes (the planner's input).
ObjectEntry table_entry(const Object& object, const std::string& name, const std::vector<Vec2>& contacts,
                        const std::vector<mechanics::BoundClass>& classes, const FitRequest& request = {});

}  // namespace pullbounds::online
