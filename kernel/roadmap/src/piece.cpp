#include "dfsr/roadmap/piece.hpp"

namespace dfsr {
namespace {

// Keeps the rows that own a face, in their original order, and renumbers the faces. The rows
// are `rows`, then `extra` if given (a cut, without copying the rows to append it).
Piece Compact(const Polytope& rows, PolytopeGeometry geometry, const Halfspace* extra = nullptr) {
  Piece out;
  if (geometry.empty()) return out;
  const std::size_t m = rows.size() + (extra ? 1 : 0);
  thread_local std::vector<int> remap;
  remap.assign(m, -1);
  for (const auto& f : geometry.faces)
    if (f.row >= 0) remap[static_cast<std::size_t>(f.row)] = 0;
  out.poly.Reserve(geometry.faces.size());
  for (std::size_t i = 0; i < m; ++i) {
    if (remap[i] < 0) continue;
    remap[i] = static_cast<int>(out.poly.size());
    out.poly.AddUnitRow(i < rows.size() ? rows.row(i) : *extra);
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
  return Compact(poly, Clip(geometry, poly.rows(), h, static_cast<int>(poly.size())), &h);
}

void Piece::ClippedEach(std::span<const Halfspace> cuts, std::vector<Piece>& out) const {
  out.clear();
  if (empty()) {
    out.resize(cuts.size());
    return;
  }
  thread_local std::vector<PolytopeGeometry> clipped;
  ClipEach(geometry, poly.rows(), cuts, static_cast<int>(poly.size()), clipped);
  out.reserve(cuts.size());
  for (std::size_t i = 0; i < cuts.size(); ++i)
    out.push_back(Compact(poly, std::move(clipped[i]), &cuts[i]));
}

}  // namespace dfsr
