#pragma once
// Advice, not an error (docs/theory.md §4.3): where the CoP is closer to the
// contact than the grid spacing h, the rotation centres of the extreme
// motions pass close to the contact and among the support points, the moment
// functions are far from monotone there, and the bounds, though proven, are
// huge (thousands of rad/m) and costly to prove. A grid finer than the CoP's
// distance brings them back to the continuum's. Pure function: thread-safe.

#include <string>

namespace pullbounds::mechanics {

// Empty when cop_distance >= grid_spacing; otherwise one sentence (no
// trailing newline) with both lengths in metres.
std::string near_contact_advice(double cop_distance, double grid_spacing);

}  // namespace pullbounds::mechanics
