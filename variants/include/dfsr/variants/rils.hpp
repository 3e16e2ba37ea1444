// Seed generator "rils" (Liu et al. 2017; DecompUtil's seed and line-segment decompositions):
// an ellipsoid around the seed - any sphere at a point seed; for a segment, the sphere with the
// segment as diameter, its short axes shrunk until no obstacle point is strictly inside - then
// obstacle points are taken nearest first in the ellipsoid's metric; each adds the plane
// through it tangent to the scaled ellipsoid and discards every point on or beyond that plane;
// then the local box (axis-aligned, the request's; DecompUtil's segment box is oriented along
// the segment). One code path for both forms. Points are voxel centres or corners of the
// surface voxels in the box; since points do not make the region safe for whole voxels, it ends
// with the exact repair (RepairStaticSafety), which keeps the whole seed shape.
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

 protected:
  std::optional<Polytope> DoGenerate(const SeedRequest& request, const CspaceMap& map,
                                     Rng& rng) const override {
    return Decompose(SeedShape::Point(request.seed), request.box, map, rng);
  }
  bool SupportsSegments() const override { return true; }
  std::optional<Polytope> DoGenerateAlong(const SegmentSeedRequest& request, const CspaceMap& map,
                                          Rng& rng) const override {
    return Decompose({request.p, request.q}, request.box, map, rng);
  }

 private:
  std::optional<Polytope> Decompose(const SeedShape& shape, const Aabb& box, const CspaceMap& map,
                                    Rng& rng) const;
  RilsOptions options_;
};

}  // namespace dfsr::variants
