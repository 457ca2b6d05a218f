#include "online/online_object.h"
#include "pullbounds/angles.h"

#include "mechanics/near_contact.h"

#include "cells/certify_grid.h"
#include "config/config.h"
#include "fit/fourier_fit.h"
#include "geometry/cop_rules.h"
#include "geometry/discretize.h"
#include "geometry/limits.h"
#include "geometry/polygon_validity.h"
#include "parallel/parallel_for.h"
#include "solve/fast_solver.h"
#include "sweep/sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pullbounds::online {
namespace {

namespace limits = geometry::limits;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void fail(const std::string& what, const std::string& rule) {
  throw std::invalid_argument(what + ": " + rule);
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

void check_rho(const std::vector<double>& rho, bool certify) {
  if (rho.empty()) fail("rho", "give at least one value");
  if (rho.size() > kMaxRho) fail("rho", "at most 1e7 values per call");
  for (size_t j = 0; j < rho.size(); ++j) {
    if (!(std::abs(rho[j]) <= 100.0))
      fail("rho[" + std::to_string(j) + "] = " + num(rho[j]), "must be finite and within 100 rad");
    if (certify && j > 0 && !(rho[j] > rho[j - 1] && rho[j] - rho[j - 1] < kPi / 2))
      fail("rho[" + std::to_string(j) + "]", "certify needs rho strictly increasing in steps < pi/2");
  }
  if (certify && rho.size() < 2) fail("rho", "certify needs at least two values (cells lie between them)");
}

}  // namespace

bool CurveBounds::feasible() const {
  return !status.empty() && std::all_of(status.begin(), status.end(), [](solve::BoundStatus s) {
           return s == solve::BoundStatus::Ok;
         }) && cells.all_certified();
}

std::vector<double> uniform_rho(size_t n) {
  if (n < 2 || n > kMaxRho) throw std::invalid_argument("uniform_rho: n = " + std::to_string(n) + ": must be in 2..1e7");
  std::vector<double> rho(n);
  for (size_t i = 0; i < n; ++i) rho[i] = -kPi + 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n - 1);
  rho.back() = kPi;
  return rho;
}

Object::Object(const std::vector<std::vector<Vec2>>& outline, const ObjectOptions& options) : options_(options) {
  if (outline.empty()) fail("outline", "give at least one polygon");
  if (outline.size() > 1000) fail("outline", "at most 1000 polygons");
  for (size_t i = 0; i < outline.size(); ++i) {
    if (outline[i].size() > 100000) fail("outline[" + std::to_string(i) + "]", "at most 100000 vertices");
    geometry::Polygon p{outline[i]};
    const std::string broken = geometry::polygon_rule_violation(p);
    if (!broken.empty()) fail("outline[" + std::to_string(i) + "]", broken);
    outline_.push_back(geometry::counter_clockwise(std::move(p)));
  }
  const double h = options.grid_spacing;
  if (!(h >= limits::kMinGridSpacing && h <= limits::kMaxGridSpacing))
    fail("grid_spacing = " + num(h), "must be in [1e-05, 10] m");
  const double estimate = geometry::area(outline_) / (h * h);
  if (!(estimate <= limits::kMaxSupportPoints))
    fail("grid_spacing = " + num(h), "would give about " + num(estimate) +
                                         " support points (area / spacing^2); the limit is 200000");
  const auto& disc = options.peshkin;
  if (disc.vertices < 8 || disc.vertices > 100000) fail("peshkin.vertices", "must be in 8..100000");
  if (!(disc.grid_spacing >= limits::kMinGridSpacing && disc.grid_spacing <= limits::kMaxGridSpacing))
    fail("peshkin.grid_spacing", "must be in [1e-05, 10] m");
  support_ = geometry::discretize_support(outline_, h);
  if (support_.size() < 3)
    fail("grid_spacing = " + num(h), "gives only " + std::to_string(support_.size()) + " support points; use a smaller spacing");
  centroid_ = geometry::area_centroid(outline_);
  std::vector<Vec2> vertices;
  for (const auto& p : outline_) vertices.insert(vertices.end(), p.vertices.begin(), p.vertices.end());
  hull_ = geometry::convex_hull(vertices);
  const CopChoice& c = options.cop;
  if (c.rule == CopChoice::Rule::PressPull && !geometry::press_pull_weight_ok(c.weight))
    fail("cop press_pull weight = " + num(c.weight), geometry::kPressPullWeightRule);
  if (c.rule == CopChoice::Rule::Point && !geometry::in_convex_polygon(hull_, c.point, limits::kGeometrySlack))
    fail("cop (" + num(c.point.x()) + ", " + num(c.point.y()) + ")", "lies outside the support's convex hull");
}

std::string Object::advice(const Vec2& contact) const {
  return mechanics::near_contact_advice((cop(contact) - contact).norm(), options_.grid_spacing);
}

Vec2 Object::cop(const Vec2& contact) const {
  const std::string where = "contact (" + num(contact.x()) + ", " + num(contact.y()) + ")";
  if (!(contact.allFinite() && geometry::on_or_inside(outline_, contact, limits::kGeometrySlack))) fail(where, "lies outside the object");
  const CopChoice& c = options_.cop;
  const Vec2 cop = c.rule == CopChoice::Rule::PressPull ? geometry::press_pull_cop(centroid_, contact, c.weight)
                   : c.rule == CopChoice::Rule::Point   ? c.point
                                                        : centroid_;
  if (const std::string broken = geometry::cop_rule_violation(hull_, cop, contact); !broken.empty())
    fail("cop (" + num(cop.x()) + ", " + num(cop.y()) + ") for " + where, broken);
  return cop;
}

mechanics::SupportSet Object::support_set(const Vec2& contact, const mechanics::BoundClass& bound_class) const {
  const Vec2 c = cop(contact);
  if (const std::string broken = mechanics::class_rule_violation(bound_class, support_.size()); !broken.empty())
    fail("class " + bound_class.to_string(), broken);
  if (bound_class.kind == mechanics::ClassKind::Peshkin) {
    const double r = mechanics::peshkin_radius(outline_, c);
    const double disc_points = kPi * r * r / (options_.peshkin.grid_spacing * options_.peshkin.grid_spacing);
    if (!(disc_points <= limits::kMaxSupportPoints))
      fail("class peshkin", "the disc would get about " + num(disc_points) +
                                " points; the limit is 200000: use a larger peshkin grid_spacing");
  }
  return mechanics::make_support_set(support_, outline_, contact, c, bound_class, options_.peshkin);
}

CurveBounds Object::bounds(const Vec2& contact, const std::vector<double>& rho,
                           const mechanics::BoundClass& bound_class, const CurveOptions& options) const {
  check_rho(rho, options.certify);
  if (!(options.tolerance >= 1e-14 && options.tolerance <= 1e-2))
    fail("tolerance = " + num(options.tolerance), "must be in [1e-14, 1e-2] rad/m");
  if (options.threads < 0 || options.threads > 1024) fail("threads", "must be in 0..1024 (0: all cores)");
  const mechanics::SupportSet set = support_set(contact, bound_class);
  CurveBounds out;
  out.rho = rho;
  out.n_points = static_cast<int>(set.points.size());
  out.mass_cap = set.mass_cap;
  const size_t n = rho.size();
  out.omega_lo.assign(n, kNaN);
  out.omega_hi.assign(n, kNaN);
  out.status.assign(n, solve::BoundStatus::Ok);
  const long chunks = static_cast<long>((n + kRhoChunk - 1) / kRhoChunk);
  std::vector<long> evaluations(static_cast<size_t>(chunks), 0);
  std::vector<std::string> messages(n);
  parallel::for_each_index(chunks, options.threads, [&](long c) {
    solve::FastSolver fast(solve::FastOptions{options.tolerance});
    const size_t j0 = static_cast<size_t>(c) * kRhoChunk, j1 = std::min(n, j0 + kRhoChunk);
    for (size_t j = j0; j < j1; ++j) {
      const solve::BoundResult b = fast.solve(set, rho[j]);
      out.status[j] = b.status;
      messages[j] = b.message;
      evaluations[static_cast<size_t>(c)] += b.evaluations;
      if (b.status == solve::BoundStatus::Ok) {
        out.omega_lo[j] = b.omega_lo;
        out.omega_hi[j] = b.omega_hi;
      }
    }
  });
  for (long e : evaluations) out.evaluations += e;
  for (size_t j = 0; j < n; ++j)
    if (out.status[j] == solve::BoundStatus::Failed)
      throw std::runtime_error("bound at rho = " + num(rho[j]) + " failed (numerical: " + messages[j] +
                               "); the solver tolerance " + num(options.tolerance) + " may be too tight");
  if (!options.certify || !std::all_of(out.status.begin(), out.status.end(), [](solve::BoundStatus s) {
        return s == solve::BoundStatus::Ok;
      }))
    return out;

  // Cells in parallel over fixed pieces of kCellPiece intervals; each piece is
  // certified exactly as a sweep task certifies its grid (cells/certify_grid.h),
  // and the pieces' cell grids are joined at their shared nodes.
  constexpr size_t kCellPiece = 16;
  const size_t intervals = n - 1;
  const long pieces = static_cast<long>((intervals + kCellPiece - 1) / kCellPiece);
  std::vector<cells::GridCertificate> part(static_cast<size_t>(pieces));
  parallel::for_each_index(pieces, options.threads, [&](long p) {
    const size_t i0 = static_cast<size_t>(p) * kCellPiece, i1 = std::min(intervals, i0 + kCellPiece);
    const auto slice = [&](const std::vector<double>& v) {
      return std::vector<double>(v.begin() + static_cast<long>(i0), v.begin() + static_cast<long>(i1) + 1);
    };
    const std::vector<double> sub = slice(rho);
    part[static_cast<size_t>(p)] = cells::certify_grid(set, sub, slice(out.omega_lo), slice(out.omega_hi),
                                                       std::vector<BoundStatus>(sub.size(), BoundStatus::Ok),
                                                       options.tolerance);
  });
  for (const cells::GridCertificate& r : part) {
    out.cells.append(r.cells);  // the shared node once
    out.evaluations += r.evaluations;
  }
  return out;
}

BoundCurves fit_curves(const Object& object, const Vec2& contact, const mechanics::BoundClass& bound_class,
                       const FitRequest& request) {
  if (request.samples < 5 || request.samples > 100001 || request.samples % 2 == 0)
    fail("samples = " + std::to_string(request.samples), "must be odd and in 5..100001");
  if (request.check_factor < 1 || request.check_factor > 16)
    fail("check_factor = " + std::to_string(request.check_factor), "must be in 1..16");
  if (request.max_order < 2 || request.max_order > 200) fail("max_order", "must be in 2..200");
  if (!(request.fit_tolerance > 0.0 && request.fit_tolerance <= 1e3)) fail("fit_tolerance", "must be in (0, 1000] rad/m");
  const std::vector<double> samples = uniform_rho(request.samples);
  const std::vector<double> dense = sweep::dense_grid(samples, request.check_factor);
  CurveOptions co;
  co.threads = request.threads;
  co.tolerance = request.tolerance;
  co.certify = true;
  const CurveBounds b = object.bounds(contact, dense, bound_class, co);

  BoundCurves out;
  out.class_key = bound_class.key();
  out.n_points = b.n_points;
  out.fit_method = FitMethod::Conservative;
  out.feasible = b.feasible();
  const size_t f = static_cast<size_t>(request.check_factor);
  for (size_t j = 0; j < dense.size(); j += f) {
    out.omega_lo.push_back(out.feasible ? b.omega_lo[j] : 0.0);
    out.omega_hi.push_back(out.feasible ? b.omega_hi[j] : 0.0);
  }
  if (!out.feasible) return out;
  out.cells = b.cells;
  config::FitOptions fo;
  fo.tolerance = request.fit_tolerance;
  fo.max_order = request.max_order;
  fo.check_factor = request.check_factor;
  fit::CurveFit fits[2];
  parallel::for_each_index(2, request.threads, [&](long side) {
    fits[side] = side == 0 ? fit::fit_curve(samples, out.omega_hi, dense, b.omega_hi, fit::Side::Upper, fo, &out.cells)
                           : fit::fit_curve(samples, out.omega_lo, dense, b.omega_lo, fit::Side::Lower, fo, &out.cells);
  });
  for (int side = 0; side < 2; ++side)
    if (!fits[side].usable())
      throw std::runtime_error(std::string(side == 0 ? "upper" : "lower") + " fit for class " + bound_class.to_string() +
                               " is not proven safe: " + fits[side].message);
  out.upper = fits[0].series;
  out.lower = fits[1].series;
  out.max_error_check_upper = fits[0].max_error_check;
  out.max_error_check_lower = fits[1].max_error_check;
  return out;
}

ObjectEntry table_entry(const Object& object, const std::string& name, const std::vector<Vec2>& contacts,
                        const std::vector<mechanics::BoundClass>& classes, const FitRequest& request) {
  if (contacts.empty() || contacts.size() > 1000) fail("contacts", "give 1..1000 contacts");
  if (classes.empty() || classes.size() > 100) fail("classes", "give 1..100 classes");
  ObjectEntry e;
  e.name = name;
  e.grid_spacing = object.options().grid_spacing;
  for (const auto& p : object.outline()) {
    e.outline.emplace_back();
    for (const Vec2& v : p.vertices) e.outline.back().push_back({v.x(), v.y()});
  }
  for (const Vec2& v : object.support_points()) e.support.push_back({v.x(), v.y()});
  for (const Vec2& c : contacts) {
    ContactEntry ce;
    const Vec2 cop = object.cop(c);
    ce.contact = {c.x(), c.y()};
    ce.cop = {cop.x(), cop.y()};
    ce.rho = uniform_rho(request.samples);
    for (const auto& cls : classes) ce.classes.push_back(fit_curves(object, c, cls, request));
    e.contacts.push_back(std::move(ce));
  }
  return e;
}

}  // namespace pullbounds::online
