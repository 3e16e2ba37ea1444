// Triangle meshes of a scene's parts: a polytope's boundary (each face polygon fanned into
// triangles from its first vertex; faces are convex and CCW seen from outside, so the
// triangles are too), an oriented box, an axis-aligned voxel.
#pragma once

#include <array>
#include <vector>

#include "dfsr/viz/palette.hpp"

namespace dfsr::viz {

/// Vertices with colours and triangles with colours; `part` says which scene item (polytope
/// index, or -1) each triangle belongs to.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Rgb> vertex_colours;
  std::vector<std::array<int, 3>> triangles;
  std::vector<Rgb> triangle_colours;
  std::vector<int> part;

  /// Appends a polytope's boundary: its own vertices (not shared with other parts).
  void AddPolytope(const PolytopeGeometry& geometry, Rgb colour, int part_index);
  /// Appends the box's 12 triangles (8 vertices), outward.
  void AddBox(const std::array<Vec3, 8>& corners, Rgb colour, int part_index);
  void AddObb(const Obb& box, Rgb colour, int part_index);
  void AddAabb(const Aabb& box, Rgb colour, int part_index);
};

/// The 8 corners of an axis-aligned box, in Obb::Corners() order (bit a of the index set:
/// +half along axis a).
std::array<Vec3, 8> CornersOf(const Aabb& box);
/// The 12 edges of a box as corner index pairs (for wireframes).
const std::array<std::array<int, 2>, 12>& BoxEdges();

}  // namespace dfsr::viz
