// Every solver over every class on the same hard cases (manif-style: one
// parameterised suite, {fast, reference, cell, outer} x {exact, fraction,
// peshkin}): rho = 0, +-1e-8, +-pi/2, pi - 1e-8, -pi + 1e-8, +-pi, for a
// plate with its CoP at the centroid and with the CoP 0.4 mm from the
// contact (a twentieth of the grid spacing, where the bounds are steepest and
// the rotation centre carries mass), at 1, 1e-3 and 1e3 times its size.
//
// The yardstick is independent of the code under test: CGAL's exact LP over
// the class at one omega (support/cor_oracle.h), asked beyond every claimed
// end at just-beyond, random and grid omegas and at every omega where the
// rotation centre crosses the COR region's boundary (the steps of the moment
// functions). No distribution may be feasible there:
// - fast, reference: the point interval at rho;
// - cell: every certified cell of a grid rho - 1e-3, rho, rho + 1e-3
//   (clipped to [-pi, pi], refined by the solver), probed at both ends and
//   the middle of each cell with the cell's lines evaluated there;
// - outer (the continuous object's bounds): for exact and Peshkin the
//   discrete class's measures are measures on the region, so the discrete
//   oracle's feasible omegas must lie inside too; for the fraction class
//   (whose discrete and continuous models are not nested) the uniform density,
//   which has its CoP at the centroid, must rotate at a rate inside.
// An empty class must be empty for the oracle too.

#include "cells/cell_solver.h"
#include "geometry/cop_rules.h"
#include "geometry/discretize.h"
#include "geometry/shapes.h"
#include "outer/outer_cells.h"
#include "outer/outer_solver.h"
#include "pullbounds/angles.h"
#include "solve/cor_breakpoints.h"
#include "solve/fast_solver.h"
#include "solve/frame_problem.h"
#include "solve/reference_solver.h"
#include "support/cor_oracle.h"
#include "support/cor_probe.h"
#include "support/outer_fixtures.h"
#include "support/solver_test_names.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace {

using pullbounds::kPi;

enum class Solver { Fast, Reference, Cell, Outer };
const char* name_of(Solver s) {
  switch (s) {
    case Solver::Fast: return "fast";
    case Solver::Reference: return "reference";
    case Solver::Cell: return "cell";
    case Solver::Outer: return "outer";
  }
  return "?";
}

const std::vector<double> kEdgeRho{0.0,        1e-8,          -1e-8,          0.5 * kPi, -0.5 * kPi,
                                   kPi - 1e-8, -kPi + 1e-8,    kPi,            -kPi};

// A 60 mm x 40 mm plate on an 8 mm grid, held on its right edge off centre,
// every length times `scale` (tiny and huge objects: omegas scale by 1 / scale).
struct Plate {
  double scale;
  pg::Region outline;
  double h;
  pg::Vec2 contact;
  pg::Vec2 cop;
  bool cop_at_centroid;
  pm::PeshkinDisc disc;
  std::vector<pg::Vec2> quadrature;  // h / 16 grid: the uniform density's stand-in
  Plate(bool near_contact, double scale_)
      : scale(scale_),
        outline{pg::rectangle(0.06 * scale_, 0.04 * scale_)},
        h(0.008 * scale_),
        contact(0.03 * scale_, 0.008 * scale_),
        cop_at_centroid(!near_contact),
        quadrature(pg::discretize_interior_grid(outline, h / 16)) {
    // The quadrature's own centre of mass (a quarter of its spacing off the
    // area centroid: the grid is not centred on the plate), so that the
    // uniform yardstick below has exactly the problem's CoP.
    pg::Vec2 centroid = pg::Vec2::Zero();
    for (const auto& q : quadrature) centroid += q;
    centroid /= static_cast<double>(quadrature.size());
    const double d = (centroid - contact).norm();
    cop = near_contact ? pg::press_pull_cop(centroid, contact, 1.0 - 0.0004 * scale / d) : centroid;
    disc.grid_spacing = h;
  }
  pm::SupportSet set(const BoundClass& bc) const {
    return pm::make_support_set(pg::discretize_support(outline, h), outline, contact, cop, bc, disc);
  }
};

// The rotation rate of the uniform density on the region (CoP the
// centroid), the density taken on the plate's quadrature grid.
double uniform_rate(const Plate& p, double rho) {
  return pt::outer_fixtures::uniform_rate(p.quadrature, p.contact, p.cop, rho, 1e4 / p.scale, 1e-12);
}

// The omegas where the rotation centre crosses the COR region's boundary,
// and one relative 1e-9 to either side: where the moment functions step.
std::vector<double> steps_at(const pm::SupportSet& set, double rho) {
  const ps::FrameProblem fp = ps::make_frame_problem(set, rho);
  const double w = fp.bracket_end();
  std::vector<double> out;
  for (double b : ps::cor_breakpoints(fp, std::min(0.0, w), std::max(0.0, w)))
    for (double f : {1.0 - 1e-9, 1.0, 1.0 + 1e-9}) out.push_back(b * f);
  return out;
}

class SolverMatrix : public ::testing::TestWithParam<std::tuple<Solver, std::string>> {};

TEST_P(SolverMatrix, NoFeasibleOmegaBeyondAnyClaimedEndOnTheEdgeCases) {
  const auto [solver, spelling] = GetParam();
  const BoundClass bc = pm::parse_bound_class(spelling);
  std::mt19937_64 rng(20261224);
  pt::Verdict v;
  long checked = 0, empty = 0;
  for (const double scale : {1.0, 1e-3, 1e3})
  for (const bool near_contact : {false, true}) {
    const Plate plate(near_contact, scale);
    const pm::SupportSet set = plate.set(bc);
    for (const double rho : kEdgeRho) {
      const std::string what = std::string(name_of(solver)) + " " + spelling +
                               (near_contact ? " CoP near the contact" : " CoP at the centroid") + " scale " +
                               std::to_string(scale) + " rho " + std::to_string(rho);
      const ps::BoundResult point = ps::FastSolver().solve(set, rho);
      ASSERT_NE(point.status, ps::BoundStatus::Failed) << what << ": " << point.message;
      if (point.status == ps::BoundStatus::InfeasibleClass) {
        // Empty for the oracle too: no omega has a distribution of the class.
        EXPECT_FALSE(pt::CorOracle(set, rho).extreme(0.0, true).has_value()) << what;
        ++empty;
        continue;
      }
      const std::vector<double> steps = steps_at(set, rho);
      switch (solver) {
        case Solver::Fast:
          pt::probe(set, rho, point.omega_lo, point.omega_hi, rng, 4, v, what, 12, steps);
          ++checked;
          break;
        case Solver::Reference: {
          const ps::BoundResult r = ps::solve_reference(set, rho);
          ASSERT_EQ(r.status, ps::BoundStatus::Ok) << what << ": " << r.message;
          EXPECT_LE(r.omega_lo, r.omega_hi) << what;
          pt::probe(set, rho, r.omega_lo, r.omega_hi, rng, 4, v, what, 12, steps);
          ++checked;
          break;
        }
        case Solver::Cell: {
          std::vector<double> grid;
          for (double r : {rho - 1e-3, rho, rho + 1e-3})
            if (r >= -kPi && r <= kPi && (grid.empty() || r > grid.back())) grid.push_back(r);
          const ps::CellCertificate cert = ps::certify_cells(set, grid);
          ASSERT_EQ(cert.cells.size() + 1, cert.rho.size()) << what;
          for (size_t c = 0; c < cert.cells.size(); ++c) {
            const ps::CellResult& cell = cert.cells[c];
            ASSERT_EQ(cell.status, ps::BoundStatus::Ok) << what << " cell " << c << ": " << cert.message;
            const double a = cert.rho[c], b = cert.rho[c + 1];
            for (double r : {a, 0.5 * (a + b), b}) {
              pt::probe(set, r, cell.lower.at(r), cell.upper.at(r), rng, 1, v, what + " cell at " + std::to_string(r),
                        4, steps_at(set, r));
              ++checked;
            }
          }
          break;
        }
        case Solver::Outer: {
          const pm::OuterSet outer = pm::make_outer_set(plate.outline, plate.h, plate.contact, plate.cop, bc, plate.disc);
          const ps::OuterResult o = ps::OuterSolver().solve(outer, rho, rho, point.omega_lo, point.omega_hi);
          ASSERT_NE(o.status, ps::BoundStatus::Failed) << what << ": " << o.message;
          if (o.status != ps::BoundStatus::Ok) break;  // the continuum class may be empty where the discrete is not
          EXPECT_LE(o.outer_lo, o.outer_hi) << what;
          if (bc.kind != ClassKind::Fraction) {
            pt::probe(set, rho, o.outer_lo, o.outer_hi, rng, 4, v, what, 12, steps);
            ++checked;
          } else if (plate.cop_at_centroid) {
            const double star = uniform_rate(plate, rho);
            const double slack = 1e-3 * (1.0 + std::abs(star));  // the quadrature's O(h / 16)
            EXPECT_LE(o.outer_lo, star + slack) << what;
            EXPECT_GE(o.outer_hi, star - slack) << what;
            ++checked;
          }
          break;
        }
      }
    }
  }
  std::printf("%s %s: %ld intervals checked by %ld oracle probes, %ld empty, %ld unsafe (worst %.3g rad/m)\n",
              name_of(solver), spelling.c_str(), checked, v.probes, empty, v.unsafe, v.worst);
  EXPECT_EQ(v.unsafe, 0) << v.first;
  EXPECT_GT(checked, 8);
}

INSTANTIATE_TEST_SUITE_P(
    AllSolversAllClasses, SolverMatrix,
    ::testing::Combine(::testing::Values(Solver::Fast, Solver::Reference, Solver::Cell, Solver::Outer),
                       ::testing::Values(std::string("exact"), std::string("fraction:0.5"), std::string("peshkin"))),
    [](const ::testing::TestParamInfo<SolverMatrix::ParamType>& info) {
      std::string cls = std::get<1>(info.param);
      for (char& ch : cls)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return std::string(name_of(std::get<0>(info.param))) + "_" + cls;
    });

}  // namespace
