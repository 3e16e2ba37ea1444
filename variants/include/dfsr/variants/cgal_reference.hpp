// Exact CGAL references for the geometry kernel (vertex enumeration, volume, small LPs), used by
// the oracle tests. CGAL types stay in the one translation unit that implements these.
#pragma once

#include <span>
#include <vector>

#include "dfsr/geometry/lp.hpp"
#include "dfsr/geometry/polytope.hpp"

namespace dfsr::cgal {

/// Vertices of a bounded polytope by CGAL::halfspace_intersection_3 with exact constructions,
/// rounded to double at the end. interior_point must lie strictly inside every row.
/// Throws dfsr::Error if it does not.
std::vector<Vec3> CgalVertices(const Polytope& p, const Vec3& interior_point);

/// Exact volume (m^3) of the same polyhedron, rounded to double at the end.
double CgalVolume(const Polytope& p, const Vec3& interior_point);

struct CgalLpResult {
  LpStatus status = LpStatus::kInfeasible;
  double value = 0.0;  ///< Optimal c·x (exact, rounded), if status is kOptimal.
  LpVec x = LpVec::Zero();
};

/// min c·x s.t. rows (first dim entries), solved exactly (CGAL::solve_linear_program with
/// CGAL::Gmpzf on the double inputs). If bound is finite, |x_j| <= bound is added, as
/// dfsr::SolveLp does; with bound = infinity the variables are free (a true kUnbounded).
CgalLpResult CgalLpMinimum(int dim, const LpVec& c, std::span<const LpRow> rows, double bound);

}  // namespace dfsr::cgal
