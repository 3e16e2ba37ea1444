// Exact triangle / axis-aligned box overlap, for voxelising meshes by their triangles.
#pragma once

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr::datasets {

/// Does the closed triangle (a, b, c) meet the closed box? The separating-axis test of
/// Akenine-Möller ("Fast 3D triangle-box overlap testing", 2001): 13 candidate axes (the 3
/// box normals, the triangle's normal, the 9 cross products of box and triangle edges); the
/// sets are disjoint iff one of them separates. Touching counts as overlap (conservative for
/// occupancy). Degenerate triangles (segments, points) are handled: a zero axis separates
/// nothing and is skipped.
bool TriangleOverlapsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box);

}  // namespace dfsr::datasets
