#pragma once
/// \file
/// How a table's Fourier fits were made and what they are proven to
/// dominate (docs/theory.md §6, §9-§10), as a table stores them (the strings
/// below are the attribute values of tables/SCHEMA.md and the config keys of
/// configs/README.md).

#include "pullbounds/visibility.h"

#include <stdexcept>
#include <string>

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

/// Least squares on the samples, or conservative: a quadratic programme that
/// keeps the fit on the safe side of every certified cell, proven afterwards.
enum class FitMethod { LeastSquares, Conservative };
/// "least_squares", "conservative".
inline const char* to_string(FitMethod method) {
  return method == FitMethod::LeastSquares ? "least_squares" : "conservative";
}
/// The inverse of to_string; throws std::invalid_argument naming the choices.
inline FitMethod parse_fit_method(const std::string& text) {
  if (text == "least_squares") return FitMethod::LeastSquares;
  if (text == "conservative") return FitMethod::Conservative;
  throw std::invalid_argument("'" + text + "': fit method must be least_squares or conservative");
}

/// What the fits are proven to dominate: the certified cells of the discrete
/// support points, or those and the outer cells of the continuous object.
enum class Dominates { InnerCells, Outer };
/// "inner_cells", "outer".
inline const char* to_string(Dominates d) { return d == Dominates::Outer ? "outer" : "inner_cells"; }
/// The inverse of to_string; throws std::invalid_argument naming the choices.
inline Dominates parse_dominates(const std::string& text) {
  if (text == "inner_cells") return Dominates::InnerCells;
  if (text == "outer") return Dominates::Outer;
  throw std::invalid_argument("'" + text + "': must be inner_cells or outer");
}

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
