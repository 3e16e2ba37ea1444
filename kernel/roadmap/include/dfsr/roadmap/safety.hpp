// The legacy volume rule (a clipped intersection volume above 1e-9 m^3 is a violation). It is
// no longer the safety oracle: it passes a voxel corner pushed 1 mm into a leaf (0.87·δ^3 m^3)
// and clips with the clipper that built the pieces. The oracle is dfsr/variants/
// exact_safety.hpp (a ball of radius > 1e-7 m, exact LP on the rows); this stays so that
// tests/cgal/exact_safety_test.cpp can show the weakness it replaced.
#pragma once

#include <span>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/roadmap/cspace.hpp"
#include "dfsr/roadmap/piece.hpp"

namespace dfsr {

struct SafetyOptions {
  /// An intersection of volume above this (m^3) is a violation; a 1e-7 m slab of a voxel face
  /// is 4e-9 m^3, so this is float noise, not a tolerance on safety.
  double volume_tol = 1e-9;
};

/// Does the polytope's interior meet the box's interior (volume of the intersection)?
bool InteriorsMeet(const Piece& piece, const Polytope& box, const SafetyOptions& options = {});

/// Number of blocked c-space voxels whose cube meets the piece's interior, plus 1 if the piece
/// leaves the map bounds. Scans every blocked voxel in the piece's AABB.
std::size_t StaticViolations(const Piece& piece, const CspaceMap& map,
                             const SafetyOptions& options = {});

}  // namespace dfsr
