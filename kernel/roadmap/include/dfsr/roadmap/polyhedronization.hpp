// Map polyhedronization (the paper's Algorithm 1): cover the free c-space with convex
// polytopes grown from random uncovered seeds inside local boxes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "dfsr/roadmap/piece.hpp"
#include "dfsr/roadmap/seed_generator.hpp"

namespace dfsr {

struct PolyhedronizationOptions {
  /// Stop when this fraction of free c-space voxels is covered (rho_e).
  double target_coverage = 0.9;
  /// Stop after this many seeds (S), good or not.
  std::size_t max_samples = 30000;
  /// Local box half-sizes around the seed (m), clipped to the map (DESIGN.md §5: ±2.5 m).
  Vec3 box_half = Vec3(2.5, 2.5, 2.5);
  /// IsGoodPoly: minimum volume, in voxel volumes (8: a 2x2x2 block).
  double min_volume_voxels = 8.0;
  /// IsGoodPoly: minimum Chebyshev radius, in voxel edges (0.5: a voxel's inscribed ball).
  double min_radius_voxels = 0.5;
  /// A seed whose polytope is not good is not drawn again (the generators are deterministic,
  /// so it would fail again). Algorithm 1 as printed redraws it; on maps with thin free space
  /// (the real scan) that spends most samples on seeds known to fail.
  bool retire_failed_seeds = true;
  std::uint64_t seed = 1;
  /// Worker threads for the generator calls (0 = std::thread::hardware_concurrency()). The
  /// result does not depend on it: see `batch`.
  int threads = 1;
  /// Seeds drawn per round (without replacement, with the Rng of `seed`); each gets its own Rng,
  /// HashCombine(seed, draw index), so the batch, not the thread count, fixes the result. The
  /// round's polytopes are then accepted in draw order as in the serial Algorithm 1; a seed
  /// covered by an earlier polytope of its round is skipped and not counted as a sample.
  std::size_t batch = 16;
  /// Called after every accepted polytope with (polytopes, coverage); may be empty.
  std::function<void(std::size_t, double)> progress;
};

struct PolyhedronizationResult {
  std::vector<Piece> polytopes;
  double coverage = 0.0;
  std::size_t samples = 0;
  std::size_t rejected = 0;
  std::size_t free_voxels = 0;
  double seconds = 0.0;
  std::vector<double> polytope_seconds;  ///< Generator time per sample.
};

PolyhedronizationResult Polyhedronize(const CspaceMap& map, const SeedGenerator& generator,
                                      const PolyhedronizationOptions& options);

}  // namespace dfsr
