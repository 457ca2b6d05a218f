#pragma once
// Random n-pods (docs/theory.md §8): n elliptical feet, foot i inside the angular
// sector [2 pi i / n, 2 pi (i+1) / n] of a disc of radius r centred at the
// origin, centre uniform over the sector, random orientation and aspect ratio,
// area (area_fraction +- area_jitter) / n of the disc's area.

#include "geometry/polygon.h"

#include <cstdint>

namespace pullbounds::geometry {

struct NpodOptions {
  int feet = 3;
  double radius = 0.125;          // metres
  double area_fraction = 0.10;    // of the disc, shared by all feet
  double area_jitter = 0.025;     // +- on area_fraction
  double max_aspect = 3.0;        // major / minor semi-axis, drawn in [1, max_aspect]
  int foot_vertices = 48;         // polygon vertices per foot
  int max_attempts = 100000;      // rejection-sampling budget per foot
};

struct Npod {
  Region feet;                    // foot i is feet[i]
  std::vector<Vec2> foot_centres;
};

// Deterministic in (options, seed). Throws std::runtime_error if a foot cannot
// be placed within max_attempts (an impossible option set).
Npod generate_npod(const NpodOptions& options, uint64_t seed);

}  // namespace pullbounds::geometry
