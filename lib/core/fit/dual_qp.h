#pragma once
// Strictly convex quadratic programs by the dual active-set method of
// Goldfarb and Idnani (Math. Programming 27, 1983):
//
//   minimise   1/2 x^T G x + g^T x
//   subject to E^T x = e          (columns of E: equality normals)
//              C^T x >= c         (columns of C: inequality normals)
//
// G must be symmetric positive definite (callers add a small ridge). The
// method starts at the unconstrained minimum, projected onto the
// equalities, and repeatedly adds the most violated inequality, taking
// primal-dual steps that keep every active multiplier >= 0 and dropping a
// constraint whose multiplier would turn negative. Each addition strictly
// increases the objective, so no active set repeats and the method ends in
// finitely many steps at the unique optimum (or reports the problem
// infeasible). Unlike a primal active-set method it never holds more active
// rows than are linearly independent, which is what the many, nearly
// parallel constraints of a conservative fit need.
//
// This implementation forms the reduced matrices directly each step
// (O(n q^2 + q^3), n unknowns, q active), which is fast for the fits' n <= 70.
// Pure function: thread-safe.

#include <Eigen/Core>

#include <string>

namespace pullbounds::fit {

struct DualQpOptions {
  double feasibility_tolerance = 1e-12;  // a constraint counts as satisfied when C^T x - c >= -this
  double dependence_tolerance = 1e-13;   // |z . n| below this (relative) treats a normal as dependent
  int max_iterations = 2000;             // additions plus drops
};

struct DualQpResult {
  enum class Status { Optimal, Infeasible, IterationLimit, NotConvex };
  Status status = Status::Optimal;
  Eigen::VectorXd x;
  int iterations = 0;
  int active = 0;  // active inequalities at the end
  std::string message;
  bool ok() const { return status == Status::Optimal; }
};

DualQpResult solve_dual_qp(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::MatrixXd& E,
                           const Eigen::VectorXd& e, const Eigen::MatrixXd& C, const Eigen::VectorXd& c,
                           const DualQpOptions& options = {});

}  // namespace pullbounds::fit
