#pragma once
// The short names the solver tests use: pm (mechanics), ps (solve), pg and
// geometry (geometry), pt (test support); BoundClass and ClassKind.

#include "mechanics/bound_class.h"

namespace pullbounds::testing {}
namespace pm = pullbounds::mechanics;
namespace ps = pullbounds::solve;
namespace pg = pullbounds::geometry;
namespace geometry = pullbounds::geometry;
namespace pt = pullbounds::testing;
using pm::BoundClass;
using pm::ClassKind;
