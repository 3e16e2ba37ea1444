#include "dfsr/planning/linear_solver.hpp"

#include <string>

#include "dfsr/geometry/types.hpp"

namespace dfsr::planning {

void LinearSolver::Factor(const SparseMatrix& k) {
  if (k.rows() != k.cols() || k.rows() == 0)
    throw Error("linear solver '" + spec() + "': the matrix is " + std::to_string(k.rows()) + "x" +
                std::to_string(k.cols()) + ", not square and non-empty");
  n_ = -1;
  SparseMatrix compressed;
  const SparseMatrix* m = &k;
  if (!k.isCompressed()) {
    compressed = k;
    compressed.makeCompressed();
    m = &compressed;
  }
  if (!DoFactor(*m))
    throw Error("linear solver '" + spec() + "': factorisation failed (matrix not SPD?)");
  n_ = k.rows();
  ++factorizations_;
}

Eigen::VectorXd LinearSolver::Solve(const Eigen::VectorXd& b) const {
  if (n_ < 0) throw Error("linear solver '" + spec() + "': Solve before Factor");
  if (b.size() != n_)
    throw Error("linear solver '" + spec() + "': right-hand side of size " +
                std::to_string(b.size()) + " for a " + std::to_string(n_) + "x" +
                std::to_string(n_) + " matrix");
  return DoSolve(b);
}

}  // namespace dfsr::planning
