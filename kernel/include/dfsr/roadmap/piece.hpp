// A bounded convex polytope together with its geometry (vertices, faces, AABB, volume,
// centroid): the unit the roadmap stores and the seams exchange.
#pragma once

#include "dfsr/polytope.hpp"
#include "dfsr/polytope_geometry.hpp"

namespace dfsr {

struct Piece {
  Polytope poly;              ///< Irredundant rows; geometry.faces[i].row indexes these.
  PolytopeGeometry geometry;  ///< Empty geometry = empty piece.

  bool empty() const { return geometry.empty(); }

  /// Geometry of p, then p without its redundant rows (face rows remapped).
  static Piece FromPolytope(const Polytope& p);
  /// This piece cut by h (the part where h holds), computed by clipping the cached geometry.
  Piece Clipped(const Halfspace& h) const;
};

}  // namespace dfsr
