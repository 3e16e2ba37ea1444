// A bounded convex polytope together with its geometry (vertices, faces, AABB, volume,
// centroid): the unit the roadmap stores and the seams exchange.
#pragma once

#include <span>
#include <vector>

#include "dfsr/geometry/polytope.hpp"
#include "dfsr/geometry/polytope_geometry.hpp"

namespace dfsr {

struct Piece {
  Polytope poly;              ///< Irredundant rows; geometry.faces[i].row indexes these.
  PolytopeGeometry geometry;  ///< Empty geometry = empty piece.

  bool empty() const { return geometry.empty(); }

  /// Geometry of p, then p without its redundant rows (face rows remapped).
  static Piece FromPolytope(const Polytope& p);
  /// This piece cut by h (the part where h holds), computed by clipping the cached geometry.
  Piece Clipped(const Halfspace& h) const;
  /// out[i] = Clipped(cuts[i]) for every i, bit for bit, with the cached geometry converted
  /// for the clipper once (a decomposition cuts one piece by six planes).
  void ClippedEach(std::span<const Halfspace> cuts, std::vector<Piece>& out) const;
};

/// True if some row has every point at most `margin` inside it (SignedDistance >= -margin):
/// then the convex hull of the points meets the rows' polytope within a slab of that thickness.
/// With the vertices of one convex solid and the rows of another, margin 0 is an exact
/// separation test; a positive margin proves the intersection holds no ball wider than it.
/// `inner` (optional): a point of the points' convex hull (a solid's centroid). Every point at
/// most margin inside a row puts `inner` there too, so a row with `inner` deeper (by 1e-12, for
/// rounding) is settled without the scan: the same answer, fewer dot products.
bool SeparatedByARow(std::span<const Halfspace> rows, std::span<const Vec3> points, double margin,
                     const Vec3* inner = nullptr);

}  // namespace dfsr
