// Seed generator "rils" (Liu et al. 2017; DecompUtil's seed decomposition): obstacle points
// are taken nearest first; each adds the plane through it tangent to the sphere at the seed
// and discards every point on or beyond that plane; then the local box. Points are voxel
// centres or corners of the surface voxels in the box; since points do not make the region
// safe for whole voxels, it ends with the exact repair (RepairStaticSafety).
#pragma once

#include "dfsr/roadmap/seed_generator.hpp"

namespace dfsr::variants {

struct RilsOptions {
  /// Which points of each surface voxel are obstacles. Centres: fewer points, more repair.
  ObstaclePoints points = ObstaclePoints::kCentres;
  /// Run the exact repair (false only to measure how unsafe the raw output is).
  bool repair = true;
};

class Rils final : public SeedGenerator {
 public:
  explicit Rils(RilsOptions options = {}) : options_(options) {}
  std::string spec() const override;

 protected:
  std::optional<Polytope> DoGenerate(const SeedRequest& request, const CspaceMap& map,
                                     Rng& rng) const override;

 private:
  RilsOptions options_;
};

}  // namespace dfsr::variants
