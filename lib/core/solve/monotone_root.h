#pragma once
// Root of a non-increasing function F of one variable (docs/theory.md §4), by
// safeguarded Newton inside a bracket. Shared by the point solver
// (fast_solver.h) and the certified-cell solver (cell_solver.h): both feed it
// an LP value and its envelope-theorem derivative.
//
// Contract: F is non-increasing on [a, b]; F(a) >= 0 >= F(b) where a_known /
// b_known say so (an end not known is confirmed by one evaluation when the
// bracket has shrunk onto it, and the bracket is moved outwards by its width
// if the sign is wrong, at most `max_bracket_expansions` times). Terminates
// when b - a <= tolerance with both signs established (the tolerance raised
// to kToleranceUlps ulps of the bracket where it is below that); a Newton step shorter
// than half the tolerance is lengthened by kStraddleShare * tolerance towards
// the side the sign of F(w) gives (not the step's: it may round to 0 next to
// w), so that the root is straddled; steps never cross RootSearch::jumps.
// Every bracket end is an evaluation (or a caller's known sign), so where
// the search starts and how it steps decide only its cost. Returns the
// *outer* side of the final bracket for the
// requested end (a for Lower, b for Upper): the returned value is on the
// infeasible side of the true root, i.e. a valid bound.
//
// Header-only template; no state: thread-safe if `evaluate` is.

#include "pullbounds/bound_side.h"
#include "solve/bound_result.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pullbounds::solve {

// Newton is abandoned for bisection when a step is not at least this much
// shorter than the step two iterations before (guaranteed linear progress).
inline constexpr double kNewtonContraction = 0.5;
// Straddle: a converged Newton step is lengthened by this share of the tolerance.
inline constexpr double kStraddleShare = 0.25;
// The tolerance is never below this many units in the last place of the
// bracket's larger end: a bracket narrower than a few ulps cannot shrink
// (measured: a 1 mm object with the CoP 6 um from the contact has omega_hi
// ~1.2e6 rad/m, where a 1e-10 rad/m tolerance is below one ulp).
inline constexpr double kToleranceUlps = 16.0;

// An evaluation that fails numerically (not an empty class) is retried at up
// to this many points moved towards the bracket's middle, by 1e-6, 1e-4,
// 1e-2 of the distance: a basis that is singular at one omega (a COR column
// nearly collinear with the edge that holds the CoP) is not at the next. The
// bracket is then moved to where the evaluation was made, so every bracket
// end is still an evaluation. Where the retries fail too and both signs are
// established, the bracket's outer side is returned (valid, looser than the
// tolerance by at most the bracket's width); otherwise the search fails.
inline constexpr int kEvaluationRetries = 3;

// The tolerance a search on [a, b] can meet (see kToleranceUlps).
inline double attainable_tolerance(double tolerance, double a, double b) {
  return std::max(tolerance, kToleranceUlps * std::numeric_limits<double>::epsilon() *
                                 std::max(std::abs(a), std::abs(b)));
}

using RootEnd = pullbounds::BoundSide;  // which end a root search is for (pullbounds/bound_side.h)

struct RootEval {
  bool ok = false;
  bool infeasible = false;
  double value = 0.0;       // F(w)
  double derivative = 0.0;  // F'(w) (<= 0), or NaN when unknown
};

struct RootSearch {
  double tolerance = 1e-10;      // on w, in the caller's (scaled) units
  int max_evaluations = 200;
  int max_bracket_expansions = 40;
  // When the bracket shrinks onto an end whose sign was not known and that
  // end has the "wrong" sign: false moves the bracket outwards; true returns
  // that end as the root (for a caller whose F is only meaningful inside [a, b]).
  bool clamp_to_bracket = false;
  // Where F may jump (increasing, the caller's units; none by default). F is
  // smooth only between them, so no step crosses one: a Newton or bisection
  // step that would is cut to the jump's near side (kStraddleShare *
  // tolerance before it), and from there it goes to the far side. A root at
  // a jump then takes two evaluations instead of a bisection down to the
  // tolerance.
  const double* jumps = nullptr;
  int jump_count = 0;
};

// The next iterate from w towards `next` under RootSearch::jumps (see there).
inline double respect_jumps(double w, double next, double a, double b, double margin, const RootSearch& search) {
  const double dir = next > w ? 1.0 : -1.0;
  double nearest = NAN;  // the jump strictly between w and next closest to w
  for (int k = 0; k < search.jump_count; ++k) {
    const double j = search.jumps[k];
    if (dir * (j - w) > 0.0 && dir * (next - j) > 0.0 && !(dir * (j - nearest) >= 0.0)) nearest = j;
  }
  if (!(nearest == nearest)) return next;
  const double near_side = nearest - dir * margin, far_side = nearest + dir * margin;
  const double cut = dir * (near_side - w) > 0.5 * margin ? near_side : far_side;
  return cut > a && cut < b ? cut : next;
}

struct RootOutcome {
  BoundStatus status = BoundStatus::Ok;
  double root = 0.0;      // outer side of the final bracket
  double midpoint = 0.0;  // centre of the final bracket (a warm-start guess)
  std::string message;
};

// `guess` (NaN for none) is used as the first iterate when strictly inside (a, b).
template <class Evaluate>
RootOutcome find_monotone_root(Evaluate&& evaluate, RootEnd which, double a, double b, bool a_known,
                               bool b_known, double guess, const RootSearch& search, int& evaluations) {
  RootOutcome out;
  const double tol = attainable_tolerance(search.tolerance, a, b);
  const double wend = b - a;
  double w = 0.5 * (a + b);
  if (guess > a && guess < b) w = guess;
  double step_old = b - a, step_older = b - a;
  int expansions = 0;
  int local_evals = 0;
  for (;;) {
    if (local_evals >= search.max_evaluations) {
      out.status = BoundStatus::Failed;
      out.message = "root finding did not converge within max_evaluations";
      return out;
    }
    RootEval e = evaluate(w);
    ++local_evals;
    ++evaluations;
    for (int retry = 1; !e.ok && !e.infeasible && retry <= kEvaluationRetries; ++retry) {
      const double moved = w + (0.5 * (a + b) - w) * std::pow(1e-2, kEvaluationRetries - retry);
      if (!(moved > a && moved < b) || moved == w) break;
      w = moved;
      e = evaluate(w);
      ++local_evals;
      ++evaluations;
    }
    if (!e.ok && !e.infeasible && a_known && b_known) {
      // Both signs are established: the root lies in [a, b], and its outer
      // side is a valid bound, looser than the tolerance by at most b - a.
      out.midpoint = 0.5 * (a + b);
      out.root = which == RootEnd::Lower ? a : b;
      return out;
    }
    if (!e.ok) {
      out.status = e.infeasible ? BoundStatus::InfeasibleClass : BoundStatus::Failed;
      out.message = e.infeasible ? "no distribution of the class has this CoP" : "LP iteration limit reached";
      return out;
    }
    if (e.value > 0) {
      a = w;
      a_known = true;
    } else if (e.value < 0) {
      b = w;
      b_known = true;
    } else {
      a = b = w;
      a_known = b_known = true;
    }
    if (b - a <= tol) {
      if (a_known && b_known) break;
      // The root sits at an end of the bracket: confirm that end's sign, and
      // expand outwards if the bracket was wrong.
      const double unknown = a_known ? b : a;
      if (++expansions > search.max_bracket_expansions) {
        out.status = BoundStatus::Failed;
        out.message = "bisector bracket could not be confirmed";
        return out;
      }
      const RootEval c = evaluate(unknown);
      ++local_evals;
      ++evaluations;
      if (!c.ok) {
        out.status = BoundStatus::Failed;
        out.message = "LP failed while confirming the bracket";
        return out;
      }
      const double width = std::abs(wend);
      if (search.clamp_to_bracket) {
        out.root = a_known ? b : a;  // the root is at (or beyond) the unknown end
        if (a_known ? c.value < 0 : c.value > 0) {
          // The sign is the expected one after all: the usual exit.
          out.root = which == RootEnd::Lower ? a : b;
        }
        out.midpoint = 0.5 * (a + b);
        return out;
      }
      if (!a_known) {
        if (c.value >= 0) {
          a_known = true;
          break;
        }
        b = a;
        b_known = true;
        a = a - width;  // root left of the old bracket
      } else {
        if (c.value <= 0) {
          b_known = true;
          break;
        }
        a = b;
        a_known = true;
        b = b + width;
      }
      w = 0.5 * (a + b);
      continue;
    }
    double next = e.derivative < 0 ? w - e.value / e.derivative : NAN;
    const double step = next - w;
    if (std::abs(step) < 0.5 * tol) {
      // A converged Newton step: lengthened towards the root, whose side the
      // sign of F gives (the step itself may round to 0 next to w).
      next = w + step + (e.value > 0 ? kStraddleShare * tol : -kStraddleShare * tol);
      if (!(next > a && next < b)) next = 0.5 * (a + b);
    } else if (!(next > a && next < b) || std::abs(step) > kNewtonContraction * std::abs(step_older)) {
      next = 0.5 * (a + b);
    }
    if (search.jump_count > 0 && next == next) next = respect_jumps(w, next, a, b, kStraddleShare * tol, search);
    step_older = step_old;
    step_old = next - w;
    w = next;
  }
  out.midpoint = 0.5 * (a + b);
  out.root = which == RootEnd::Lower ? a : b;
  return out;
}

}  // namespace pullbounds::solve
