// Extension point: a sparse symmetric positive definite solver (factor once, solve many), the
// linear algebra under the QP solver (qp_solver.hpp).
#pragma once

#include <Eigen/SparseCore>

#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr::planning {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Contract (tested for every registered variant against a dense Cholesky): after
/// Factor(K) with K symmetric positive definite (both triangles stored), Solve(b) returns
/// K^-1 b to working precision. Factor may be called again with another matrix.
class LinearSolver : public SeamVariant {
 public:
  virtual ~LinearSolver() = default;
  LinearSolver() = default;
  LinearSolver(const LinearSolver&) = delete;
  LinearSolver& operator=(const LinearSolver&) = delete;

  /// Throws dfsr::Error if K is not square or the factorisation fails (K not SPD).
  void Factor(const SparseMatrix& k);
  /// Throws dfsr::Error before Factor or on a size mismatch.
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;
  std::size_t factorizations() const { return factorizations_; }

 protected:
  /// Returns false if the factorisation failed.
  virtual bool DoFactor(const SparseMatrix& k) = 0;
  virtual Eigen::VectorXd DoSolve(const Eigen::VectorXd& b) const = 0;

 private:
  Eigen::Index n_ = -1;
  std::size_t factorizations_ = 0;
};

}  // namespace dfsr::planning
