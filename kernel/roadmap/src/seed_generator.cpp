#include "dfsr/roadmap/seed_generator.hpp"

#include <algorithm>
#include <array>

#include "dfsr/geometry/kernel_range.hpp"
#include "dfsr/geometry/lp.hpp"

namespace dfsr {
namespace {

// Shared by both forms: a finite, non-degenerate box inside the map that holds the point(s).
void CheckRequest(std::initializer_list<Vec3> points, const Aabb& box, const CspaceMap& map) {
  for (const Vec3& p : points)
    if (!p.allFinite()) throw Error("SeedGenerator: seed is not finite");
  if (!box.lo.allFinite() || !box.hi.allFinite())
    throw Error("SeedGenerator: local box is not finite");
  if ((box.Size().array() <= 1e-9).any())
    throw Error("SeedGenerator: local box is degenerate (a side of zero or negative length)");
  for (const Vec3& p : points)
    if (!box.Contains(p)) throw Error("SeedGenerator: seed lies outside its local box");
  if (!map.grid.bounds().ContainsPadded(box, 1e-9))
    throw Error("SeedGenerator: local box leaves the map bounds");
  RequireKernelRange(box, "SeedGenerator: the local box");
}

// The closest point of the shape to the closed cube, and the cube's closest point (returned).
Vec3 ClosestToShape(const SeedShape& s, const Vec3& lo, const Vec3& hi, Vec3& on_shape) {
  if (s.is_point()) {  // The common case, in closed form.
    on_shape = s.a;
    return s.a.cwiseMax(lo).cwiseMin(hi);
  }
  return SegmentBoxClosest(s.a, s.b, lo, hi, on_shape);
}

// Whether the shape touches (within kSegmentClearance) a blocked voxel's closed cube. Every
// blocked cube near it counts, not only surface ones: a diagonal segment can enter an interior
// voxel through an edge.
bool TouchesBlockedCube(const SeedShape& shape, const CspaceMap& map) {
  Aabb reach;
  reach.Extend(shape.a);
  reach.Extend(shape.b);
  Index3 lo, hi;
  if (!map.VoxelRange(reach.Padded(SeedGenerator::kSegmentClearance), lo, hi)) return false;
  const double h = 0.5 * map.grid.resolution();
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::size_t idx = map.grid.Index(i, j, k);
        if (!map.grid.IsBlocked(idx)) continue;
        const Vec3 c = map.grid.VoxelCenter(idx);
        Vec3 s;
        const Vec3 q = ClosestToShape(shape, c - Vec3::Constant(h), c + Vec3::Constant(h), s);
        if ((q - s).norm() < SeedGenerator::kSegmentClearance) return true;
      }
  return false;
}

}  // namespace

std::optional<Polytope> SeedGenerator::Generate(const SeedRequest& request, const CspaceMap& map,
                                                Rng& rng) const {
  CheckRequest({request.seed}, request.box, map);
  const Index3 v = map.grid.VoxelOf(request.seed);
  if (!map.grid.InBounds(v.x(), v.y(), v.z()) || map.grid.IsBlocked(v.x(), v.y(), v.z()))
    return std::nullopt;  // A seed in an obstacle has no free polytope.
  // A seed on a blocked cube's face, edge or corner (off the voxel centres Algorithm 1 draws):
  // no polytope, as for a touching segment; the generators' exact repair would have no plane
  // through the seed to cut the cube by.
  if (TouchesBlockedCube(SeedShape::Point(request.seed), map)) return std::nullopt;
  return DoGenerate(request, map, rng);
}

std::optional<Polytope> SeedGenerator::GenerateAlong(const SegmentSeedRequest& request,
                                                     const CspaceMap& map, Rng& rng) const {
  if (!supports_segments())
    throw Error("SeedGenerator " + spec() + ": no segment form (supports_segments() is false)");
  CheckRequest({request.p, request.q}, request.box, map);
  if (TouchesBlockedCube(SeedShape{request.p, request.q}, map)) return std::nullopt;
  return DoGenerateAlong(request, map, rng);
}

std::optional<Polytope> SeedGenerator::DoGenerateAlong(const SegmentSeedRequest&, const CspaceMap&,
                                                       Rng&) const {
  throw Error("SeedGenerator " + spec() + ": no segment form");
}

Vec3 SegmentBoxClosest(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi,
                       Vec3& on_segment) {
  const Vec3 e = b - a;
  // Breakpoints: where a coordinate crosses a slab face. Between two, each coordinate is below,
  // inside or above its slab throughout, so the squared distance is one quadratic.
  std::array<double, 8> ts{};
  int n = 0;
  ts[n++] = 0.0;
  ts[n++] = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (e[k] == 0.0) continue;
    for (const double bound : {lo[k], hi[k]}) {
      const double t = (bound - a[k]) / e[k];
      if (t > 0.0 && t < 1.0) ts[n++] = t;
    }
  }
  for (int i = 1; i < n; ++i)  // Insertion sort: at most 8 values.
    for (int j = i; j > 0 && ts[j] < ts[j - 1]; --j) std::swap(ts[j], ts[j - 1]);
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_q = Vec3::Zero();
  const auto consider = [&](double t) {
    const Vec3 s = a + t * e;
    const Vec3 q = s.cwiseMax(lo).cwiseMin(hi);
    if (const double d2 = (s - q).squaredNorm(); d2 < best) {
      best = d2;
      best_q = q;
      on_segment = s;
    }
  };
  for (int i = 0; i + 1 < n; ++i) {
    const double t0 = ts[i], t1 = ts[i + 1];
    consider(t0);
    const Vec3 mid = a + 0.5 * (t0 + t1) * e;
    double qa = 0.0, qb = 0.0;  // f(t) = qa t² + qb t + const on this piece.
    for (int k = 0; k < 3; ++k) {
      const double bound = mid[k] < lo[k] ? lo[k] : (mid[k] > hi[k] ? hi[k] : mid[k]);
      if (bound == mid[k]) continue;  // Inside the slab: no contribution.
      qa += e[k] * e[k];
      qb += 2.0 * e[k] * (a[k] - bound);
    }
    if (qa > 0.0) consider(std::clamp(-qb / (2.0 * qa), t0, t1));
  }
  consider(ts[n - 1]);
  return best_q;
}

int RepairStaticSafety(Polytope& poly, const SeedShape& keep, std::span<const std::uint32_t> cubes,
                       const CspaceMap& map, Rng& rng) {
  // The cube's point nearest the shape: its tangent plane keeps the shape, drops the cube.
  return RepairStaticSafety(poly, cubes, map, rng, [&keep](const Vec3& lo, const Vec3& hi) {
    Vec3 s;
    const Vec3 q = ClosestToShape(keep, lo, hi, s);
    const Vec3 dir = q - s;
    if (dir.norm() < 1e-12) throw Error("RepairStaticSafety: the seed touches an obstacle voxel");
    return Halfspace{dir, dir.dot(q)};
  });
}

int RepairStaticSafety(Polytope& poly, std::span<const std::uint32_t> cubes, const CspaceMap& map,
                       Rng& rng, const RepairCut& cut) {
  constexpr double kMeet = 1e-9;  // m: intersections thinner than this are contact, not overlap.
  // m: a cube point this deep inside every row proves the cube meets the interior as the LP
  // would decide: the cube then holds a ball of radius depth/(1+√3) >= 3.7e-9 m > kMeet in the
  // polytope (a ball in the cube's corner orthant at that point), so the LP is skipped.
  constexpr double kSureDepth = 1e-8;
  const double h = 0.5 * map.grid.resolution();
  LpWorkspace ws;
  Polytope cube;
  int added = 0;
  std::size_t last_sep = 0;  // The row that separated the previous cube: neighbours share it.
  for (std::uint32_t idx : cubes) {
    const Vec3 c = map.grid.VoxelCenter(idx);
    const auto rows = poly.rows();
    // Support test: the cube lies beyond some row (min of n·x over the cube >= d).
    const auto beyond = [&](const Halfspace& r) {
      return r.n.dot(c) - h * r.n.lpNorm<1>() >= r.d - kMeet;
    };
    bool separated = last_sep < rows.size() && beyond(rows[last_sep]);
    for (std::size_t i = 0; i < rows.size() && !separated; ++i)
      if (beyond(rows[i])) {
        separated = true;
        last_sep = i;
      }
    if (separated) continue;
    // Depth of the centre and of the 8 corners (min slack over the rows).
    std::array<double, 9> depth;
    depth.fill(std::numeric_limits<double>::infinity());
    for (const Halfspace& r : rows) {
      const double slack = r.d - r.n.dot(c);
      depth[8] = std::min(depth[8], slack);
      for (int k = 0; k < 8; ++k) {
        const double off = h * (((k & 1) ? r.n.x() : -r.n.x()) + ((k & 2) ? r.n.y() : -r.n.y()) +
                                ((k & 4) ? r.n.z() : -r.n.z()));
        depth[k] = std::min(depth[k], slack - off);
      }
    }
    if (*std::max_element(depth.begin(), depth.end()) <= kSureDepth) {
      cube = Polytope::FromAabb(Aabb::Centered(c, Vec3::Constant(h)));
      if (ChebyshevOfIntersection(poly, cube, rng, ws).radius <= kMeet) continue;
    }
    const Halfspace row = cut(c - Vec3::Constant(h), c + Vec3::Constant(h));
    poly.AddRow(row.n, row.d);
    ++added;
  }
  return added;
}

int RepairStaticSafety(Polytope& poly, const Vec3& seed, const Aabb& box, const CspaceMap& map,
                       Rng& rng) {
  std::vector<std::uint32_t> cubes;
  map.SurfaceVoxelsIn(box, cubes);
  return RepairStaticSafety(poly, SeedShape::Point(seed), cubes, map, rng);
}

}  // namespace dfsr
