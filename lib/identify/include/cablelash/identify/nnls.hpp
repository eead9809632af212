#pragma once
// Non-negative least squares on the normal equations, Lawson–Hanson's active-set method:
//   minimize 1/2 x^T G x - b^T x  subject to x >= 0,
// with G = A^T W A (symmetric positive semidefinite) and b = A^T W y. Each step solves the
// unconstrained problem on the free ("passive") set by Cholesky; the set grows by the
// coordinate of largest gradient and shrinks when a step would leave the orthant. It ends
// in finitely many steps at the exact KKT point (no tolerance on a cost), which is why
// the PI fit uses it rather than a bounded iterative solver (docs/models.md).
#include <cstddef>

#include <Eigen/Dense>

namespace cablelash {

struct NnlsResult {
  Eigen::VectorXd x;             //!< the solution, >= 0
  Eigen::VectorXd gradient;      //!< b - G x: 0 on the passive set, <= 0 where x is held at 0
  int iterations = 0;            //!< [-] passive-set changes
  bool converged = false;        //!< the KKT conditions hold (false: iteration limit)
};

/// Solves the problem above. Columns scaled to unit diagonal first (units do not matter);
/// a zero diagonal entry (a column that never varies) keeps its x at 0.
[[nodiscard]] NnlsResult solve_nnls(const Eigen::MatrixXd& G, const Eigen::VectorXd& b, int max_iterations = 0);

}  // namespace cablelash
