// Vertex enumeration (H -> V), faces, volume, centroid and redundant rows of a bounded polytope.
//
// Method: the polytope is built by clipping a start box by every row in turn (a convex
// polyhedron kept as face polygons). This gives vertices, the polygon of every irredundant row
// (so redundancy falls out for free), exact-topology volume and centroid by a tetrahedron fan,
// and costs O(m * V). A row's face is kept only if its polygon has positive area, so duplicate
// and coplanar rows collapse to one face.
#pragma once

#include <span>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/geometry/polytope.hpp"

namespace dfsr {

struct PolytopeFace {
  int row = -1;   ///< Index of the polytope row this face lies on.
  int first = 0;  ///< Its loop: PolytopeGeometry::loops[first, first + count).
  int count = 0;
};

struct PolytopeGeometry {
  std::vector<Vec3> vertices;       ///< Deduplicated (within merge_tol).
  std::vector<PolytopeFace> faces;  ///< One per irredundant row.
  /// Every face's loop, one after another: indices into `vertices`, CCW seen from outside.
  /// One buffer for all faces, not a vector per face: pieces are made by the thousand per
  /// event and a vector per face was most of their allocations.
  std::vector<int> loops;
  Aabb aabb;                     ///< Of the vertices; empty if the polytope is empty.
  double volume = 0.0;           ///< m^3.
  Vec3 centroid = Vec3::Zero();  ///< Of the solid.
  /// Largest distance from the centroid to a vertex (m): a bounding sphere that settles most
  /// plane-side questions without a scan of the vertices.
  double radius = 0.0;
  bool empty() const { return vertices.empty(); }
  /// The vertex indices of face f's loop.
  std::span<const int> Loop(const PolytopeFace& f) const {
    return {loops.data() + f.first, static_cast<std::size_t>(f.count)};
  }
};

struct GeometryOptions {
  /// Clipping starts from this box. A vertex left on it means the polytope is unbounded (or
  /// larger than the box): dfsr::Error. 1e4 m contains every map.
  double start_half_size = 1e4;
  /// A vertex within this distance of a clip plane counts as on it (m).
  double plane_tol = 1e-10;
  /// Vertices closer than this are merged (m).
  double merge_tol = 1e-9;
  /// The reference for tests: a clip's result is compacted and renumbered even when the clip
  /// knows every vertex is used (no crossing merged, no face dropped), as before that was
  /// skipped. The same bits either way (tests/clip_finish_test.cpp).
  bool always_renumber = false;
  /// The reference for tests: every face a clip touches has its area measured (the Newell
  /// vector), as before a face whose first triangle is far above the bound was passed on that
  /// alone. The same verdicts either way (tests/clip_finish_test.cpp).
  bool always_twice_area = false;
  /// The reference for tests: every clip of a geometry measures each vertex's distance to the
  /// plane, as before a plane the box of the vertices lies wholly beyond (or within) was
  /// settled on that box alone. The same verdicts either way (tests/clip_finish_test.cpp).
  bool always_distance_pass = false;
};

/// Vertices, faces, AABB, volume and centroid. An empty (or lower-dimensional, zero-volume)
/// polytope gives an empty geometry. Throws dfsr::Error if unbounded.
PolytopeGeometry ComputeGeometry(const Polytope& p, const GeometryOptions& options = {});

/// The polytope without its redundant rows (those that bound no face of positive area), in
/// their original order; of duplicate rows the first is kept. An empty polytope is returned
/// unchanged (no rows at all would mean all of R^3). Throws dfsr::Error if unbounded.
Polytope RemoveRedundantRows(const Polytope& p, const GeometryOptions& options = {});

/// Clip a geometry by one more half-space, keeping the face structure (used by
/// ComputeGeometry; exposed for cheap incremental use, e.g. pieces of a decomposition).
/// `row_index` is recorded as the new face's row.
PolytopeGeometry Clip(const PolytopeGeometry& g, const Halfspace& h, int row_index,
                      const GeometryOptions& options = {});
/// The same, with the faces' planes given: face f lies on rows[f.row] (as for the geometry of
/// a polytope with those rows). Faster, and exact to the rows rather than to a plane fitted
/// through each face's rounded vertices.
PolytopeGeometry Clip(const PolytopeGeometry& g, std::span<const Halfspace> rows,
                      const Halfspace& h, int row_index, const GeometryOptions& options = {});

/// Clip(g, rows, cuts[i], row_index, options) for every i, bit for bit, into out[i]: the
/// pieces g ∩ {cuts[i]} of one geometry (a decomposition's six), converted to the clipper's
/// form once rather than once per cut.
void ClipEach(const PolytopeGeometry& g, std::span<const Halfspace> rows,
              std::span<const Halfspace> cuts, int row_index, std::vector<PolytopeGeometry>& out,
              const GeometryOptions& options = {});

/// Geometry of an axis-aligned box (6 faces, rows 0..5 as Polytope::FromAabb orders them).
/// A box without positive size in every axis gives an empty geometry.
PolytopeGeometry BoxGeometry(const Aabb& box);

/// Hands g's arrays to this thread's pool of storage (g is left in a valid, unspecified
/// state): the clips' later results are written into it rather than into fresh allocations.
/// Results are the same bits with or without; the pool holds a bounded number of entries.
void RecycleGeometryStorage(PolytopeGeometry&& g);

}  // namespace dfsr
