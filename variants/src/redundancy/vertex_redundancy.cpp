#include "dfsr/variants/vertex_redundancy.hpp"

namespace dfsr::variants {

bool VertexRedundancy::DoContains(const Piece& a, const Piece& b) const {
  for (const Vec3& v : a.geometry.vertices)
    if (!b.poly.Contains(v, tolerance())) return false;
  return true;
}

}  // namespace dfsr::variants
