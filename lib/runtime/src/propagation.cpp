#include "pullbounds/propagation.h"
#include "pullbounds/angles.h"

#include "pullbounds_internal/dormand_prince.h"
#include "pullbounds_internal/option_rules.h"

#include <cmath>
#include <stdexcept>

namespace pullbounds {
namespace {

const BoundCurves& require_feasible(const BoundCurves& curves) {
  if (!curves.feasible)
    throw EmptyClassError("class '" + curves.class_key + "' is empty at this contact: no bounds to propagate");
  return curves;
}

}  // namespace

// The upper bound is moved up and the lower down by their step error estimates.
constexpr std::array<double, 2> kWiden{1.0, -1.0};

std::vector<std::string> PropagationOptions::validate() const {
  options::Rules r("PropagationOptions");
  r.check(tolerance >= 1e-14 && tolerance <= 1e-2, "tolerance", tolerance, "must be in [1e-14, 1e-2] rad");
  r.check(initial_step > 0.0 && initial_step <= 100.0, "initial_step", initial_step, "must be in (0, 100] m");
  r.check(max_steps_per_segment >= 1 && max_steps_per_segment <= 100000000, "max_steps_per_segment",
          max_steps_per_segment, "must be in 1..1e8");
  return r.take();
}

const char* to_string(Rates rates) { return rates == Rates::Certified ? "certified" : "fits"; }

BoundPropagator::BoundPropagator(const BoundCurves& curves, int cells)
    : upper_(require_feasible(curves), TabulatedCurve::Side::Upper, cells),
      lower_(curves, TabulatedCurve::Side::Lower, cells),
      linear_upper_(curves, LinearBound::Side::Upper),
      linear_lower_(curves, LinearBound::Side::Lower) {}

BoundsAlongPath BoundPropagator::propagate(const ContactPoint& start, const OrientationInterval& start_bounds,
                                           const std::vector<Segment>& path, const PropagationOptions& options) const {
  if (!std::isfinite(start_bounds.lower) || !std::isfinite(start_bounds.upper) || !std::isfinite(start.x) ||
      !std::isfinite(start.y))
    throw std::invalid_argument("start pose and bounds must be finite");
  if (start_bounds.lower > start_bounds.upper) throw std::invalid_argument("start bounds: lower > upper");
  if (const auto broken = options.validate(); !broken.empty())
    throw std::invalid_argument("propagate: " + options::joined(broken));
  BoundsAlongPath out;
  out.nodes.reserve(path.size() + 1);
  BoundsAlongPath::Node node;
  node.x = start.x;
  node.y = start.y;
  node.bounds = start_bounds;
  out.nodes.push_back(node);
  double hint = options.initial_step;
  for (const Segment& seg : path) {
    if (!(seg.length >= 0.0) || !std::isfinite(seg.length) || !std::isfinite(seg.heading))
      throw std::invalid_argument("segment lengths must be finite and >= 0, headings finite");
    // rho = theta - phi + pi; the curves are periodic, so no wrapping.
    const double shift = kPi - seg.heading;
    if (options.rates == Rates::Certified) {
      // Exact flows of the piecewise-linear bounds (linear_bound.h), each
      // moved to its safe side; u and l are independent scalar ODEs.
      long pieces = 0;
      const double u = linear_upper_.advance(node.bounds.upper + shift, seg.length, &pieces) - shift;
      const double l = linear_lower_.advance(node.bounds.lower + shift, seg.length, &pieces) - shift;
      out.steps += static_cast<int>(std::min<long>(pieces, 1 << 30));
      node.bounds = {l, u};
      node.s += seg.length;
      node.x += seg.length * std::cos(seg.heading);
      node.y += seg.length * std::sin(seg.heading);
      out.nodes.push_back(node);
      continue;
    }
    auto rhs = [&](const std::array<double, 2>& ul) {
      // The fits (smooth): see the header for why not the certified curves.
      return std::array<double, 2>{upper_.fit().value(ul[0] + shift), lower_.fit().value(ul[1] + shift)};
    };
    const auto ul = detail::dormand_prince<2>(rhs, std::array<double, 2>{node.bounds.upper, node.bounds.lower},
                                              seg.length, options.tolerance, hint, options.max_steps_per_segment,
                                              &out.steps, &out.rejected, &kWiden);
    node.bounds = {ul[1], ul[0]};
    node.s += seg.length;
    node.x += seg.length * std::cos(seg.heading);
    node.y += seg.length * std::sin(seg.heading);
    out.nodes.push_back(node);
  }
  return out;
}

BoundsAlongPath propagate_bounds(const BoundCurves& curves, const ContactPoint& start,
                                 const OrientationInterval& start_bounds, const std::vector<Segment>& path,
                                 const PropagationOptions& options) {
  return BoundPropagator(curves).propagate(start, start_bounds, path, options);
}

}  // namespace pullbounds
