#include "dfsr/roadmap/piece.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dfsr/geometry/pooled_capacity.hpp"

namespace dfsr {
namespace {

// Rows of pieces given back (RecyclePieceStorage), for the rows CompactInto writes; bounded
// like the geometries' pool.
constexpr std::size_t kMaxSpareRows = 4096;
thread_local std::vector<Polytope> spare_rows;

// Keeps the rows that own a face, in their original order, and renumbers the faces. The rows
// are `rows`, then `extra` if given (a cut, without copying the rows to append it). Into an
// `out` without rows, in place: a piece of a buffer is built where it stays, not moved there;
// its geometry is replaced (also by an empty one), so a slot is reused without a reset.
void CompactInto(const Polytope& rows, PolytopeGeometry&& geometry, const Halfspace* extra,
                 Piece& out) {
  if (geometry.empty()) {
    out.geometry = std::move(geometry);
    return;
  }
  const std::size_t n = rows.size();
  const std::size_t m = n + (extra ? 1 : 0);
  // A slot whose rows have no storage (its piece was moved away) takes spare rows' storage;
  // one with its own keeps it.
  if (out.poly.capacity() == 0 && !spare_rows.empty()) {
    out.poly = std::move(spare_rows.back());
    spare_rows.pop_back();
  }
  thread_local std::vector<int> remap;
  remap.assign(m, -1);
  // Through local pointers and sizes: the loops' stores (ints) could otherwise alias the
  // vectors' contents the compiler would reload.
  int* const r = remap.data();
  PolytopeFace* const faces = geometry.faces.data();
  const std::size_t nf = geometry.faces.size();
  for (std::size_t k = 0; k < nf; ++k)
    if (faces[k].row >= 0) r[faces[k].row] = 0;
  // One face per kept row. A pooled capacity, as the rows go round the pool, allocated only
  // when the rows are too small (ReservePooled's rule; a Polytope is not a vector).
  if (out.poly.capacity() < nf) out.poly.Reserve(PooledCapacity(nf));
  const Halfspace* const src = rows.rows().data();
  int next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (r[i] < 0) continue;
    r[i] = next++;
    out.poly.AddUnitRow(src[i]);
  }
  if (m > n && r[n] >= 0) {  // The cut, after the rows.
    r[n] = next++;
    out.poly.AddUnitRow(*extra);
  }
  for (std::size_t k = 0; k < nf; ++k) faces[k].row = r[faces[k].row];
  RecycleGeometryStorage(std::move(out.geometry));  // A dropped piece's, left in its slot.
  out.geometry = std::move(geometry);
}

Piece Compact(const Polytope& rows, PolytopeGeometry geometry, const Halfspace* extra = nullptr) {
  Piece out;
  CompactInto(rows, std::move(geometry), extra, out);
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

bool CentreBallProvesMeet(const Polytope& rows, const Vec3& center, double inscribed, double tol) {
  if (!(inscribed > tol)) return false;
  for (const Halfspace& h : rows.rows())
    if (h.SignedDistance(center) >= -tol) return false;
  return true;
}

double BallBetween(const Vec3& v, double depth, const Vec3& q, double rho) {
  if (!(depth > 0) || !(rho > 0)) return 0.0;
  const double t = std::min(1.0, depth / ((q - v).norm() + rho));
  return t * rho;
}

bool HullBallsProveMeet(const Piece& piece, std::span<const Halfspace, 6> faces,
                        std::span<const Vec3, 8> corners, const Vec3& center, double inscribed,
                        double tol, std::optional<double> centroid_depth) {
  // Vertices and corners are rounded (~1e-14 m off their solid); the LP's radius too.
  const double need = tol * (1 + 1e-6) + 1e-9;
  const Vec3& q = piece.geometry.centroid;
  const double rho = centroid_depth ? *centroid_depth : CentroidDepth(piece);
  if (rho > need) {
    for (const Vec3& v : piece.geometry.vertices) {
      // The ball is narrower than the depth: a vertex not `need` deep cannot prove it.
      double depth = -faces[0].SignedDistance(v);
      for (std::size_t k = 1; k < 6 && depth > need; ++k)
        depth = std::min(depth, -faces[k].SignedDistance(v));
      if (depth > need && BallBetween(v, depth, q, rho) > need) return true;
    }
  }
  if (inscribed > need) {
    // BallBetween(c, depth, ...) <= depth (1 + 4.5e-16) in floating point, so a corner whose
    // depth is at most `shallow` cannot prove it: its scan of the rows stops there (not for a
    // need <= 0, which a corner outside proves). A corner scanned to the end has depth =
    // -MaxViolation(c), the same min of the same distances.
    const double shallow = need > 0 ? need * (1 - 1e-12) : -std::numeric_limits<double>::infinity();
    const std::span<const Halfspace> rows = piece.poly.rows();
    for (const Vec3& c : corners) {
      double depth = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < rows.size() && depth > shallow; ++k)
        depth = std::min(depth, -rows[k].SignedDistance(c));
      if (depth > shallow && BallBetween(c, depth, center, inscribed) > need) return true;
    }
  }
  return false;
}

void RecyclePieceStorage(Piece&& p) {
  if (!p.poly.empty_rows() && spare_rows.size() < kMaxSpareRows) {
    p.poly.ClearRows();
    spare_rows.push_back(std::move(p.poly));
  }
  RecycleGeometryStorage(std::move(p.geometry));
}

Piece Piece::FromPolytope(const Polytope& p) { return Compact(p, ComputeGeometry(p)); }

Piece Piece::Clipped(const Halfspace& h) const {
  if (empty()) return {};
  return Compact(poly, Clip(geometry, poly.rows(), h, static_cast<int>(poly.size())), &h);
}

void Piece::ClippedEach(std::span<const Halfspace> cuts, std::vector<Piece>& out) const {
  if (empty()) {
    out.clear();
    out.resize(cuts.size());
    return;
  }
  thread_local std::vector<PolytopeGeometry> clipped;
  ClipEach(geometry, poly.rows(), cuts, static_cast<int>(poly.size()), clipped);
  // The slots are reset one by one, not destroyed and constructed again: CompactInto moves
  // the geometry in (empty or not), so only the rows need clearing.
  out.resize(cuts.size());
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    out[i].poly.ClearRows();
    CompactInto(poly, std::move(clipped[i]), &cuts[i], out[i]);
  }
}

}  // namespace dfsr
