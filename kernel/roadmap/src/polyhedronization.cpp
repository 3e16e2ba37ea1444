#include "dfsr/roadmap/polyhedronization.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <optional>

#include "dfsr/geometry/kernel_range.hpp"
#include "dfsr/geometry/lp.hpp"
#include "dfsr/roadmap/worker_pool.hpp"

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
  if (o.threads < 0) throw Error("Polyhedronize: threads must be >= 0 (0 = all cores)");
  if (o.batch == 0) throw Error("Polyhedronize: batch must be >= 1");
  RequireKernelRange(map.grid.bounds(), "Polyhedronize: the map");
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
  const Aabb bounds = g.bounds();

  // One drawn seed and what its worker computed: everything but the coverage bookkeeping,
  // which stays serial (in draw order) so the result does not depend on the thread count.
  struct Slot {
    std::uint32_t idx = 0;
    std::uint64_t draw = 0;
    SeedRequest req;
    std::optional<Piece> piece;  ///< Set iff the polytope passed IsGoodPoly.
    double seconds = 0.0;
    std::exception_ptr error;
  };
  auto work = [&](Slot& s, LpWorkspace& ws) {
    try {
      Rng seed_rng(HashCombine(o.seed, s.draw));
      const auto t0 = Clock::now();
      std::optional<Polytope> poly = generator.Generate(s.req, map, seed_rng);
      s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      if (!poly) return;
      Piece piece = Piece::FromPolytope(*poly);
      const bool good = !piece.empty() && piece.poly.Contains(s.req.seed) &&
                        piece.geometry.volume >= min_volume &&
                        Chebyshev(piece.poly, seed_rng, ws).radius >= min_radius;
      if (good) s.piece = std::move(piece);
    } catch (...) {
      s.error = std::current_exception();
    }
  };
  WorkerPool pool(o.threads);  // Threads for the whole call: rounds are a few ms each.
  std::vector<LpWorkspace> workspaces(static_cast<std::size_t>(pool.size()));
  std::vector<Slot> round;
  std::uint64_t draws = 0;

  while (!uncovered.empty() && out.samples < o.max_samples) {
    if (coverage() >= o.target_coverage) break;
    // Draw without replacement by a partial Fisher-Yates into the tail of `uncovered`, so the
    // candidates stay in place (and `position` consistent) for the acceptance below.
    const std::size_t n = std::min({o.batch, uncovered.size(), o.max_samples - out.samples});
    round.assign(n, Slot{});
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t p = rng.Below(uncovered.size() - k);
      const std::size_t q = uncovered.size() - 1 - k;
      std::swap(uncovered[p], uncovered[q]);
      position[uncovered[p]] = static_cast<std::int32_t>(p);
      position[uncovered[q]] = static_cast<std::int32_t>(q);
      Slot& s = round[k];
      s.idx = uncovered[q];
      s.draw = draws++;
      s.req.seed = g.VoxelCenter(s.idx);
      s.req.box = Aabb::Centered(s.req.seed, o.box_half).Intersection(bounds);
    }

    // One seed at a time: generator calls vary in cost, and a round holds few of them.
    pool.Run(
        n, [&](std::size_t k, int w) { work(round[k], workspaces[static_cast<std::size_t>(w)]); },
        1);

    for (Slot& s : round) {
      if (coverage() >= o.target_coverage) break;
      if (covered[s.idx]) continue;  // An earlier polytope of this round took it: not a sample.
      ++out.samples;
      out.polytope_seconds.push_back(s.seconds);
      if (s.error) std::rethrow_exception(s.error);
      if (!s.piece) {
        ++out.rejected;
        retire(s.idx);
        continue;
      }
      Piece& piece = *s.piece;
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
  }
  out.coverage = coverage();
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace dfsr
