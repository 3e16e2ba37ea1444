// Oracles: exact static and dynamic safety, checked by a path independent of the algorithms
// (clipped geometry and volumes, not the LPs the roadmap uses).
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
