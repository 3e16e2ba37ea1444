#include "dfsr/viz/mesh.hpp"

#include <cstdio>

namespace dfsr::viz {

Rgb ColourOf(PolytopeState state) {
  switch (state) {
    case PolytopeState::kComplete:
      return palette::kComplete;
    case PolytopeState::kDecomposed:
      return palette::kDecomposed;
    case PolytopeState::kPiece:
      return palette::kPiece;
  }
  return palette::kComplete;
}

std::string HexOf(Rgb c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", c.r, c.g, c.b);
  return s;
}

void TriangleMesh::AddPolytope(const PolytopeGeometry& geometry, Rgb colour, int part_index) {
  const int base = static_cast<int>(vertices.size());
  for (const Vec3& v : geometry.vertices) {
    vertices.push_back(v);
    vertex_colours.push_back(colour);
  }
  for (const PolytopeFace& f : geometry.faces) {
    const auto loop = geometry.Loop(f);
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      triangles.push_back({base + loop[0], base + loop[k], base + loop[k + 1]});
      triangle_colours.push_back(colour);
      part.push_back(part_index);
    }
  }
}

std::array<Vec3, 8> CornersOf(const Aabb& box) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i)
    for (int a = 0; a < 3; ++a)
      c[static_cast<std::size_t>(i)][a] = ((i >> a) & 1) != 0 ? box.hi[a] : box.lo[a];
  return c;
}

const std::array<std::array<int, 2>, 12>& BoxEdges() {
  static const std::array<std::array<int, 2>, 12> kEdges = {{{0, 1},
                                                             {2, 3},
                                                             {4, 5},
                                                             {6, 7},
                                                             {0, 2},
                                                             {1, 3},
                                                             {4, 6},
                                                             {5, 7},
                                                             {0, 4},
                                                             {1, 5},
                                                             {2, 6},
                                                             {3, 7}}};
  return kEdges;
}

void TriangleMesh::AddBox(const std::array<Vec3, 8>& corners, Rgb colour, int part_index) {
  // Quads CCW seen from outside for a right-handed box (corner bit a = +axis a).
  static constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  const int base = static_cast<int>(vertices.size());
  for (const Vec3& c : corners) {
    vertices.push_back(c);
    vertex_colours.push_back(colour);
  }
  for (const auto& q : kQuads) {
    triangles.push_back({base + q[0], base + q[1], base + q[2]});
    triangles.push_back({base + q[0], base + q[2], base + q[3]});
    for (int t = 0; t < 2; ++t) {
      triangle_colours.push_back(colour);
      part.push_back(part_index);
    }
  }
}

void TriangleMesh::AddObb(const Obb& box, Rgb colour, int part_index) {
  AddBox(box.Corners(), colour, part_index);
}

void TriangleMesh::AddAabb(const Aabb& box, Rgb colour, int part_index) {
  AddBox(CornersOf(box), colour, part_index);
}

}  // namespace dfsr::viz
