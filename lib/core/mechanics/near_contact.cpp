#include "mechanics/near_contact.h"

#include <cstdio>

namespace pullbounds::mechanics {

std::string near_contact_advice(double cop_distance, double grid_spacing) {
  if (!(cop_distance < grid_spacing)) return {};
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "the CoP is %.3g m from the contact, closer than the grid spacing %.3g m: the bounds there are "
                "correct but huge (the rotation centre passes close to the contact) and slow to prove; a grid "
                "spacing below %.3g m helps",
                cop_distance, grid_spacing, cop_distance);
  return buf;
}

}  // namespace pullbounds::mechanics
