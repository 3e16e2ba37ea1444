// A bounded convex polytope together with its geometry (vertices, faces, AABB, volume,
// centroid): the unit the roadmap stores and the seams exchange.
#pragma once

#include <limits>
#include <optional>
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

/// Hands p's arrays (rows and geometry) to this thread's pools of storage (p is left valid,
/// unspecified): Piece::ClippedEach's later pieces are written into them rather than into
/// fresh allocations (RecycleGeometryStorage). The same bits with or without; pools bounded.
void RecyclePieceStorage(Piece&& p);

/// -piece.poly.MaxViolation(piece.geometry.centroid): the radius of the ball at the centroid
/// inside the piece's rows, a lower bound on its Chebyshev radius. The one expression every
/// caller uses, so a value kept (Node::centroid_depth) and one computed are the same bits.
inline double CentroidDepth(const Piece& piece) {
  return -piece.poly.MaxViolation(piece.geometry.centroid);
}

/// True if some row has every point at most `margin` inside it (SignedDistance >= -margin):
/// then the convex hull of the points meets the rows' polytope within a slab of that thickness.
/// With the vertices of one convex solid and the rows of another, margin 0 is an exact
/// separation test; a positive margin proves the intersection holds no ball wider than it.
/// `inner` (optional): a point of the points' convex hull (a solid's centroid). Every point at
/// most margin inside a row puts `inner` there too, so a row with `inner` deeper (by 1e-12, for
/// rounding) is settled without the scan: the same answer, fewer dot products.
bool SeparatedByARow(std::span<const Halfspace> rows, std::span<const Vec3> points, double margin,
                     const Vec3* inner = nullptr);

/// std::min(-rows.MaxViolation(center), inscribed) > tol (the ball B(center, inscribed) of a
/// box, cut to the rows' depth at its centre, is wider than tol), with the rows' scan stopped at
/// the first that has the centre at most tol deep. The same verdict for a finite `inscribed`
/// (MaxViolation skips a NaN distance, and so does the scan's `>=`).
bool CentreBallProvesMeet(const Polytope& rows, const Vec3& center, double inscribed, double tol);

/// Radius of a ball proven inside both of two convex solids A and B, from a point v with the
/// ball B(v, depth) inside B (v in A) and a ball B(q, rho) inside A: the ball of radius t rho
/// around v + t (q - v), t = min(1, depth / (|q - v| + rho)), lies in the hull of v and
/// B(q, rho) (so in A) and within depth of v (so in B). 0 if depth or rho is not positive.
double BallBetween(const Vec3& v, double depth, const Vec3& q, double rho);

/// True if the two BallBetween certificates prove that the piece and the box (`faces`, its
/// `corners` and `inscribed` ball B(center, half.minCoeff())) share a ball wider than `tol`,
/// with a margin far above an overlap LP's rounding, so that the LP would say so too: a
/// vertex of the piece deep in the box with the piece's centroid ball, or a corner of the box
/// deep in the piece with the box's inscribed ball. False says nothing. `centroid_depth`:
/// CentroidDepth(piece) if the caller has it (a node keeps it), or nullopt: computed here.
bool HullBallsProveMeet(const Piece& piece, std::span<const Halfspace, 6> faces,
                        std::span<const Vec3, 8> corners, const Vec3& center, double inscribed,
                        double tol, std::optional<double> centroid_depth = std::nullopt);

}  // namespace dfsr
