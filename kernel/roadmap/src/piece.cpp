#include "dfsr/roadmap/piece.hpp"

namespace dfsr {
namespace {

// Keeps the rows that own a face, in their original order, and renumbers the faces.
Piece Compact(const Polytope& rows, PolytopeGeometry geometry) {
  Piece out;
  if (geometry.empty()) return out;
  std::vector<int> remap(rows.size(), -1);
  for (const auto& f : geometry.faces)
    if (f.row >= 0) remap[static_cast<std::size_t>(f.row)] = 0;
  out.poly.Reserve(geometry.faces.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (remap[i] < 0) continue;
    remap[i] = static_cast<int>(out.poly.size());
    out.poly.AddUnitRow(rows.row(i));
  }
  for (auto& f : geometry.faces) f.row = remap[static_cast<std::size_t>(f.row)];
  out.geometry = std::move(geometry);
  return out;
}

}  // namespace

bool SeparatedByARow(std::span<const Halfspace> rows, std::span<const Vec3> points, double margin,
                     const Vec3* inner) {
  constexpr double kSure = 1e-12;  // Far above the rounding of a signed distance (~1e-14 m).
  for (const Halfspace& r : rows) {
    if (inner != nullptr && r.SignedDistance(*inner) < -margin - kSure) continue;
    bool beyond = true;
    for (const Vec3& v : points)
      if (r.SignedDistance(v) < -margin) {
        beyond = false;
        break;
      }
    if (beyond) return true;
  }
  return false;
}

Piece Piece::FromPolytope(const Polytope& p) { return Compact(p, ComputeGeometry(p)); }

Piece Piece::Clipped(const Halfspace& h) const {
  if (empty()) return {};
  Polytope rows = poly;
  rows.AddUnitRow(h);
  return Compact(rows, Clip(geometry, poly.rows(), h, static_cast<int>(poly.size())));
}

}  // namespace dfsr
