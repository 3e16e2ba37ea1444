// The two registered SPD solvers: SuiteSparse's CHOLMOD (through Eigen's CholmodSupport) and
// Eigen's own SimplicialLDLT.
#pragma once

#include <memory>
#include <string>

#include "dfsr/planning/linear_solver.hpp"

namespace dfsr::planning {

/// mode: "auto" (CHOLMOD chooses simplicial or supernodal), "simplicial", "supernodal".
std::unique_ptr<LinearSolver> MakeCholmodSolver(const std::string& mode);
/// Eigen::SimplicialLDLT with AMD ordering.
std::unique_ptr<LinearSolver> MakeEigenLdltSolver();

}  // namespace dfsr::planning
