#include "dfsr/roadmap/polyhedronization.hpp"

#include <chrono>

#include "dfsr/lp.hpp"

namespace dfsr {

PolyhedronizationResult Polyhedronize(const CspaceMap& map, const SeedGenerator& generator,
                                      const PolyhedronizationOptions& o) {
  if (!(o.target_coverage > 0.0 && o.target_coverage <= 1.0))
    throw Error("Polyhedronize: target_coverage must be in (0, 1]");
  if (!o.box_half.allFinite() || (o.box_half.array() <= 0.0).any())
    throw Error("Polyhedronize: box_half must be finite and positive");
  if (!std::isfinite(o.min_volume_voxels) || !std::isfinite(o.min_radius_voxels) ||
      o.min_volume_voxels < 0 || o.min_radius_voxels < 0)
    throw Error("Polyhedronize: min_volume_voxels and min_radius_voxels must be finite and >= 0");
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const OccupancyGrid& g = map.grid;
  PolyhedronizationResult out;

  // Uncovered free voxels, with positions for O(1) removal: seeds are drawn uniformly from them.
  std::vector<std::uint32_t> uncovered;
  std::vector<std::int32_t> position(g.size(), -1);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!g.IsBlocked(i)) {
      position[i] = static_cast<std::int32_t>(uncovered.size());
      uncovered.push_back(static_cast<std::uint32_t>(i));
    }
  out.free_voxels = uncovered.size();
  if (out.free_voxels == 0) throw Error("Polyhedronize: the map has no free c-space voxel");
  auto drop_candidate = [&](std::uint32_t idx) {
    const std::int32_t p = position[idx];
    if (p < 0) return;
    const std::uint32_t last = uncovered.back();
    uncovered[static_cast<std::size_t>(p)] = last;
    position[last] = p;
    uncovered.pop_back();
    position[idx] = -1;
  };

  const double res = g.resolution();
  const double min_volume = o.min_volume_voxels * res * res * res;
  const double min_radius = o.min_radius_voxels * res;
  // `uncovered` holds the seed candidates; a retired seed leaves it without being covered.
  std::vector<std::uint8_t> covered(g.size(), 0);
  std::size_t covered_count = 0;
  auto coverage = [&] {
    return static_cast<double>(covered_count) / static_cast<double>(out.free_voxels);
  };
  auto retire = [&](std::uint32_t idx) {
    if (o.retire_failed_seeds) drop_candidate(idx);
  };
  Rng rng(o.seed);
  LpWorkspace ws;
  const Aabb bounds = g.bounds();
  while (!uncovered.empty() && out.samples < o.max_samples) {
    if (coverage() >= o.target_coverage) break;
    const std::uint32_t idx = uncovered[rng.Below(uncovered.size())];
    SeedRequest req;
    req.seed = g.VoxelCenter(idx);
    req.box = Aabb::Centered(req.seed, o.box_half).Intersection(bounds);
    ++out.samples;
    const auto t0 = Clock::now();
    std::optional<Polytope> poly = generator.Generate(req, map, rng);
    out.polytope_seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (!poly) {
      ++out.rejected;
      retire(idx);
      continue;
    }
    Piece piece = Piece::FromPolytope(*poly);
    const bool good = !piece.empty() && piece.poly.Contains(req.seed) &&
                      piece.geometry.volume >= min_volume &&
                      Chebyshev(piece.poly, rng, ws).radius >= min_radius;
    if (!good) {
      ++out.rejected;
      retire(idx);
      continue;
    }
    Index3 lo, hi;
    if (map.VoxelRange(piece.geometry.aabb, lo, hi))
      for (int k = lo.z(); k <= hi.z(); ++k)
        for (int j = lo.y(); j <= hi.y(); ++j)
          for (int i = lo.x(); i <= hi.x(); ++i) {
            const std::size_t v = g.Index(i, j, k);
            if (covered[v] || g.IsBlocked(v) || !piece.poly.Contains(g.VoxelCenter(i, j, k)))
              continue;
            covered[v] = 1;
            ++covered_count;
            drop_candidate(static_cast<std::uint32_t>(v));
          }
    out.polytopes.push_back(std::move(piece));
    out.coverage = coverage();
    if (o.progress) o.progress(out.polytopes.size(), out.coverage);
  }
  out.coverage = coverage();
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace dfsr
