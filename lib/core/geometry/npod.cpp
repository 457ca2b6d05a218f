#include "geometry/npod.h"
#include "pullbounds/angles.h"

#include "geometry/random.h"
#include "geometry/shapes.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pullbounds::geometry {
namespace {

// True when every vertex lies in the closed sector [lo, hi] of the disc of radius r.
bool in_sector(const Polygon& foot, double lo, double hi, double r) {
  for (const Vec2& v : foot.vertices) {
    if (v.norm() > r) return false;
    double angle = std::atan2(v.y(), v.x());
    if (angle < lo) angle += 2.0 * kPi;
    if (angle < lo || angle > hi) return false;
  }
  return true;
}

}  // namespace

Npod generate_npod(const NpodOptions& o, uint64_t seed) {
  Random rng(seed);
  Npod pod;
  const double sector = 2.0 * kPi / o.feet;
  const double disc_area = kPi * o.radius * o.radius;
  for (int i = 0; i < o.feet; ++i) {
    const double lo = sector * i, hi = sector * (i + 1);
    // Area fixed per foot (one draw), then shape and position by rejection.
    const double fraction = rng.uniform(o.area_fraction - o.area_jitter, o.area_fraction + o.area_jitter);
    const double foot_area = fraction * disc_area / o.feet;
    bool placed = false;
    for (int attempt = 0; attempt < o.max_attempts && !placed; ++attempt) {
      // Centre uniform by area over the sector: radius ~ r sqrt(U).
      const double rc = o.radius * std::sqrt(rng.uniform());
      const double tc = rng.uniform(lo, hi);
      const double aspect = rng.uniform(1.0, o.max_aspect);
      const double angle = rng.uniform(0.0, kPi);
      const double b = std::sqrt(foot_area / (kPi * aspect));
      const double a = aspect * b;
      const Vec2 centre(rc * std::cos(tc), rc * std::sin(tc));
      Polygon foot = ellipse(a, b, o.foot_vertices, centre, angle);
      if (!in_sector(foot, lo, hi, o.radius)) continue;
      pod.feet.push_back(std::move(foot));
      pod.foot_centres.push_back(centre);
      placed = true;
    }
    if (!placed)
      throw std::runtime_error("n-pod generator: could not place foot " + std::to_string(i) +
                               " inside its sector after " + std::to_string(o.max_attempts) +
                               " attempts");
  }
  return pod;
}

}  // namespace pullbounds::geometry
