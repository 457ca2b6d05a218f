#include "pullbounds/dubins.h"
#include "pullbounds/angles.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pullbounds {
namespace {

double mod2pi(double a) {
  const double t = std::fmod(a, 2.0 * kPi);
  return t < 0.0 ? t + 2.0 * kPi : t;
}

// Segment kinds of each word: +1 left, -1 right, 0 straight.
std::array<int, 3> kinds(DubinsPath::Word w) {
  switch (w) {
    case DubinsPath::Word::LSL: return {1, 0, 1};
    case DubinsPath::Word::RSR: return {-1, 0, -1};
    case DubinsPath::Word::LSR: return {1, 0, -1};
    case DubinsPath::Word::RSL: return {-1, 0, 1};
    case DubinsPath::Word::RLR: return {-1, 1, -1};
    case DubinsPath::Word::LRL: return {1, -1, 1};
  }
  return {0, 0, 0};
}

Pose2 advance(const Pose2& p, int kind, double s, double r) {
  if (kind == 0) return {p.x + s * std::cos(p.heading), p.y + s * std::sin(p.heading), p.heading};
  // Arc of radius r about the centre to the left (kind +1) or right (-1).
  const double dh = kind * s / r;
  const double cx = p.x - kind * r * std::sin(p.heading), cy = p.y + kind * r * std::cos(p.heading);
  const double h = p.heading + dh;
  return {cx + kind * r * std::sin(h), cy - kind * r * std::cos(h), h};
}

}  // namespace

Pose2 DubinsPath::at(double s) const {
  s = std::max(0.0, std::min(s, length()));
  const auto k = kinds(word);
  Pose2 p = start;
  for (int i = 0; i < 3; ++i) {
    const double take = std::min(s, lengths[static_cast<size_t>(i)]);
    p = advance(p, k[static_cast<size_t>(i)], take, radius);
    s -= take;
    if (s <= 0.0) break;
  }
  return p;
}

std::string DubinsPath::word_name() const {
  static const char* names[] = {"LSL", "RSR", "LSR", "RSL", "RLR", "LRL"};
  return names[static_cast<int>(word)];
}

std::vector<DubinsPath> dubins_candidates(const Pose2& start, const Pose2& goal, double radius) {
  if (!(radius > 0.0)) throw std::invalid_argument("Dubins turning radius must be > 0");
  const double dx = goal.x - start.x, dy = goal.y - start.y;
  const double d = std::hypot(dx, dy) / radius;
  const double theta = d > 0.0 ? std::atan2(dy, dx) : 0.0;
  const double a = mod2pi(start.heading - theta), b = mod2pi(goal.heading - theta);
  const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b), cab = std::cos(a - b);
  std::vector<DubinsPath> out;
  auto add = [&](DubinsPath::Word w, double t, double p, double q) {
    if (!(t >= 0.0 && p >= 0.0 && q >= 0.0) || !std::isfinite(t + p + q)) return;
    DubinsPath path;
    path.word = w;
    path.start = start;
    path.radius = radius;
    path.lengths = {t * radius, p * radius, q * radius};
    out.push_back(path);
  };
  {  // LSL
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(cb - ca, d + sa - sb);
      add(DubinsPath::Word::LSL, mod2pi(-a + tmp), std::sqrt(p2), mod2pi(b - tmp));
    }
  }
  {  // RSR
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(ca - cb, d - sa + sb);
      add(DubinsPath::Word::RSR, mod2pi(a - tmp), std::sqrt(p2), mod2pi(-b + tmp));
    }
  }
  {  // LSR
    const double p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      add(DubinsPath::Word::LSR, mod2pi(-a + tmp), p, mod2pi(-b + tmp));
    }
  }
  {  // RSL
    const double p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      add(DubinsPath::Word::RSL, mod2pi(a - tmp), p, mod2pi(b - tmp));
    }
  }
  {  // RLR
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    if (std::abs(tmp) <= 1.0) {
      const double p = mod2pi(2.0 * kPi - std::acos(tmp));
      const double t = mod2pi(a - std::atan2(ca - cb, d - sa + sb) + p / 2.0);
      add(DubinsPath::Word::RLR, t, p, mod2pi(a - b - t + p));
    }
  }
  {  // LRL
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    if (std::abs(tmp) <= 1.0) {
      const double p = mod2pi(2.0 * kPi - std::acos(tmp));
      const double t = mod2pi(-a - std::atan2(ca - cb, d + sa - sb) + p / 2.0);
      add(DubinsPath::Word::LRL, t, p, mod2pi(b - a - t + p));
    }
  }
  return out;
}

DubinsPath shortest_dubins(const Pose2& start, const Pose2& goal, double radius) {
  const auto all = dubins_candidates(start, goal, radius);
  if (all.empty()) throw std::logic_error("no Dubins word exists (cannot happen: CSC words always do)");
  const DubinsPath* best = &all.front();
  for (const auto& p : all)
    if (p.length() < best->length()) best = &p;
  return *best;
}

}  // namespace pullbounds
