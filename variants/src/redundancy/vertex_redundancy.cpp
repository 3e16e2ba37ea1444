#include "dfsr/variants/vertex_redundancy.hpp"

#include <sstream>

namespace dfsr::variants {

std::string VertexRedundancy::spec() const {
  std::ostringstream s;
  s << "vertex(tol=" << tolerance() << ")";
  return s.str();
}

bool VertexRedundancy::DoContains(const Piece& a, const Piece& b) const {
  for (const Vec3& v : a.geometry.vertices)
    if (!b.poly.Contains(v, tolerance())) return false;
  return true;
}

}  // namespace dfsr::variants
