#pragma once
/// \file
/// The one 2-D point type of the public API (metres; the frame is the one the
/// field that holds it names: body frame for a table's contacts and CoPs,
/// world frame for a contact's position along a path).

#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

struct Point2 {
  double x = 0, y = 0;
};

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
