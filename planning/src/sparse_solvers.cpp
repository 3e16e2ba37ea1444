#include "sparse_solvers.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <vector>

namespace dfsr::planning {
namespace {

/// The sparsity pattern of a compressed matrix: symbolic analysis is redone only when it
/// changes (the pattern is the same for every ρ of one QP).
class Pattern {
 public:
  /// True if k's pattern differs from the last one seen (and remembers k's).
  bool Changed(const SparseMatrix& k) {
    const auto* outer = k.outerIndexPtr();
    const auto* inner = k.innerIndexPtr();
    const auto n = static_cast<std::size_t>(k.outerSize());
    const auto nnz = static_cast<std::size_t>(k.nonZeros());
    if (rows_ == k.rows() && outer_.size() == n + 1 && inner_.size() == nnz &&
        std::equal(outer_.begin(), outer_.end(), outer) &&
        std::equal(inner_.begin(), inner_.end(), inner))
      return false;
    rows_ = k.rows();
    outer_.assign(outer, outer + n + 1);
    inner_.assign(inner, inner + nnz);
    return true;
  }

 private:
  Eigen::Index rows_ = -1;
  std::vector<int> outer_, inner_;
};

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(const std::string& mode) {
    if (mode == "simplicial")
      llt_.setMode(Eigen::CholmodSimplicialLLt);
    else if (mode == "supernodal")
      llt_.setMode(Eigen::CholmodSupernodalLLt);
    else
      llt_.setMode(Eigen::CholmodAuto);
  }

 protected:
  bool DoFactor(const SparseMatrix& k) override {
    if (pattern_.Changed(k)) llt_.analyzePattern(k);
    llt_.factorize(k);
    // CHOLMOD reports a non-positive pivot as a warning status; in its simplicial LDL' form
    // (which "auto" picks for small matrices) an indefinite matrix factors with a negative D,
    // whose log-determinant is NaN.
    return llt_.info() == Eigen::Success && llt_.cholmod().status == CHOLMOD_OK &&
           std::isfinite(llt_.logDeterminant());
  }
  Eigen::VectorXd DoSolve(const Eigen::VectorXd& b) const override { return llt_.solve(b); }

 private:
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> llt_;
  Pattern pattern_;
};

class EigenLdltSolver final : public LinearSolver {
 protected:
  bool DoFactor(const SparseMatrix& k) override {
    if (pattern_.Changed(k)) ldlt_.analyzePattern(k);
    ldlt_.factorize(k);
    // LDLT succeeds on indefinite matrices too: an SPD matrix has a positive D.
    return ldlt_.info() == Eigen::Success && (ldlt_.vectorD().array() > 0.0).all();
  }
  Eigen::VectorXd DoSolve(const Eigen::VectorXd& b) const override { return ldlt_.solve(b); }

 private:
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt_;
  Pattern pattern_;
};

}  // namespace

std::unique_ptr<LinearSolver> MakeCholmodSolver(const std::string& mode) {
  return std::make_unique<CholmodSolver>(mode);
}
std::unique_ptr<LinearSolver> MakeEigenLdltSolver() { return std::make_unique<EigenLdltSolver>(); }

}  // namespace dfsr::planning
