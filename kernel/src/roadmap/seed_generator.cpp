#include "dfsr/roadmap/seed_generator.hpp"

#include "dfsr/lp.hpp"

namespace dfsr {

std::optional<Polytope> SeedGenerator::Generate(const SeedRequest& request, const CspaceMap& map,
                                                Rng& rng) const {
  const Aabb& box = request.box;
  if (!request.seed.allFinite()) throw Error("SeedGenerator: seed is not finite");
  if (!box.lo.allFinite() || !box.hi.allFinite())
    throw Error("SeedGenerator: local box is not finite");
  if ((box.Size().array() <= 1e-9).any())
    throw Error("SeedGenerator: local box is degenerate (a side of zero or negative length)");
  if (!box.Contains(request.seed)) throw Error("SeedGenerator: seed lies outside its local box");
  if (!map.grid.bounds().Padded(1e-9).Contains(box.lo) ||
      !map.grid.bounds().Padded(1e-9).Contains(box.hi))
    throw Error("SeedGenerator: local box leaves the map bounds");
  const Index3 v = map.grid.VoxelOf(request.seed);
  if (!map.grid.InBounds(v.x(), v.y(), v.z()) || map.grid.IsBlocked(v.x(), v.y(), v.z()))
    return std::nullopt;  // A seed in an obstacle has no free polytope.
  return DoGenerate(request, map, rng);
}

int RepairStaticSafety(Polytope& poly, const Vec3& seed, const Aabb& box, const CspaceMap& map,
                       Rng& rng) {
  constexpr double kMeet = 1e-9;  // m: intersections thinner than this are contact, not overlap.
  std::vector<std::uint32_t> cubes;
  map.SurfaceVoxelsIn(box, cubes);
  const double h = 0.5 * map.grid.resolution();
  LpWorkspace ws;
  Polytope cube;
  int added = 0;
  for (std::uint32_t idx : cubes) {
    const Vec3 c = map.grid.VoxelCenter(idx);
    // Support test: the cube lies beyond some row (min of n·x over the cube >= d).
    bool separated = false;
    for (const Halfspace& r : poly.rows())
      if (r.n.dot(c) - h * r.n.lpNorm<1>() >= r.d - kMeet) {
        separated = true;
        break;
      }
    if (separated) continue;
    cube = Polytope::FromAabb(Aabb::Centered(c, Vec3::Constant(h)));
    if (ChebyshevOfIntersection(poly, cube, rng, ws).radius <= kMeet) continue;
    // The cube's point nearest the seed: its tangent plane keeps the seed and drops the cube.
    const Vec3 q = seed.cwiseMax(c - Vec3::Constant(h)).cwiseMin(c + Vec3::Constant(h));
    const Vec3 dir = q - seed;
    if (dir.norm() < 1e-12) throw Error("RepairStaticSafety: seed lies in an obstacle voxel");
    poly.AddRow(dir, dir.dot(q));
    ++added;
  }
  return added;
}

}  // namespace dfsr
