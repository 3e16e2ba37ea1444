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
  if (!std::isfinite(o.min_volume) || !std::isfinite(o.min_radius))
    throw Error("Polyhedronize: min_volume and min_radius must be finite");
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const OccupancyGrid& g = map.grid;
  PolyhedronizationResult out;

  // Uncovered free voxels, with positions for O(1) removal: seeds are drawn uniformly from it.
  std::vector<std::uint32_t> uncovered;
  std::vector<std::int32_t> position(g.size(), -1);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!g.IsBlocked(i)) {
      position[i] = static_cast<std::int32_t>(uncovered.size());
      uncovered.push_back(static_cast<std::uint32_t>(i));
    }
  out.free_voxels = uncovered.size();
  if (out.free_voxels == 0) throw Error("Polyhedronize: the map has no free c-space voxel");
  auto cover = [&](std::uint32_t idx) {
    const std::int32_t p = position[idx];
    if (p < 0) return;
    const std::uint32_t last = uncovered.back();
    uncovered[static_cast<std::size_t>(p)] = last;
    position[last] = p;
    uncovered.pop_back();
    position[idx] = -1;
  };

  Rng rng(o.seed);
  LpWorkspace ws;
  const Aabb bounds = g.bounds();
  while (!uncovered.empty() && out.samples < o.max_samples) {
    const double rho = 1.0 - static_cast<double>(uncovered.size()) / static_cast<double>(out.free_voxels);
    if (rho >= o.target_coverage) break;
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
      continue;
    }
    Piece piece = Piece::FromPolytope(*poly);
    const bool good = !piece.empty() && piece.poly.Contains(req.seed) &&
                      piece.geometry.volume >= o.min_volume &&
                      Chebyshev(piece.poly, rng, ws).radius >= o.min_radius;
    if (!good) {
      ++out.rejected;
      continue;
    }
    Index3 lo, hi;
    if (map.VoxelRange(piece.geometry.aabb, lo, hi))
      for (int k = lo.z(); k <= hi.z(); ++k)
        for (int j = lo.y(); j <= hi.y(); ++j)
          for (int i = lo.x(); i <= hi.x(); ++i) {
            const std::size_t v = g.Index(i, j, k);
            if (position[v] >= 0 && piece.poly.Contains(g.VoxelCenter(i, j, k)))
              cover(static_cast<std::uint32_t>(v));
          }
    out.polytopes.push_back(std::move(piece));
    out.coverage = 1.0 - static_cast<double>(uncovered.size()) / static_cast<double>(out.free_voxels);
    if (o.progress) o.progress(out.polytopes.size(), out.coverage);
  }
  out.coverage = 1.0 - static_cast<double>(uncovered.size()) / static_cast<double>(out.free_voxels);
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace dfsr
