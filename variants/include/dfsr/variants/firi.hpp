// Seed generator "firi" (Wang et al., Fast Iterative Region Inflation, T-RO 2025; GCOPTER's
// firi.hpp): alternate (1) restrictive inflation - in the frame of the current ellipsoid, one
// plane per obstacle point that keeps the seed, then greedy selection nearest first among box
// and point planes - and (2) the MVIE of the new polytope, warm-started from the last one.
// Obstacle points are voxel centres or corners of the surface voxels in the box; since points
// do not make the region safe for whole voxels, it ends with the exact repair, cutting each
// offending cube by the plane tangent to the last ellipsoid's scaled level set at the cube's
// nearest point in that metric (FIRI's own geometry); if that loses the seed, Euclidean cuts
// about the ellipsoid centre, then halfway to the seed, then the seed shape itself.
#pragma once

#include <vector>

#include "dfsr/geometry/mvie.hpp"
#include "dfsr/roadmap/seed_generator.hpp"

namespace dfsr::variants {

struct FiriOptions {
  enum class Mode { kVolume, kFixed };
  /// Which points of each surface voxel are obstacles (as in rils).
  ObstaclePoints points = ObstaclePoints::kCentres;
  /// kVolume: stop when an MVIE gains less than volume_tol relative volume (the T-RO paper), or
  /// after max_iterations inflations. kFixed: exactly `iterations` inflations and one MVIE
  /// between each two (GCOPTER: 4 inflations, 3 MVIEs).
  Mode mode = Mode::kVolume;
  double volume_tol = 0.02;  ///< Relative ellipsoid-volume gain (dimensionless).
  /// Cap on inflations in kVolume. 10: on the test maps the 2 % test stops after 3-6, so the cap
  /// only bounds rare slow creeps (each extra round costs one MVIE).
  int max_iterations = 10;
  int iterations = 4;  ///< Inflations in kFixed (1 = the rils region).
  bool repair = true;  ///< Run the exact repair (false only to measure the raw output).
};

/// What one run did (for tests and benchmarks).
struct FiriTrace {
  int inflations = 0;
  int mvies = 0;
  std::vector<double> volumes;  ///< Ellipsoid volume (m³) after each MVIE.
};

class Firi final : public SeedGenerator {
 public:
  explicit Firi(FiriOptions options = {});

  /// The generator with its trace. Does not validate the request: call Generate for that.
  std::optional<Polytope> Run(const SeedRequest& request, const CspaceMap& map, Rng& rng,
                              FiriTrace* trace) const;
  /// Either form: the polytope keeps the whole shape (restrictive inflation against [a, b]).
  std::optional<Polytope> Grow(const SeedShape& shape, const Aabb& box, const CspaceMap& map,
                               Rng& rng, FiriTrace* trace) const;

 protected:
  std::optional<Polytope> DoGenerate(const SeedRequest& request, const CspaceMap& map,
                                     Rng& rng) const override {
    return Run(request, map, rng, nullptr);
  }
  bool SupportsSegments() const override { return true; }
  std::optional<Polytope> DoGenerateAlong(const SegmentSeedRequest& request, const CspaceMap& map,
                                          Rng& rng) const override {
    return Grow({request.p, request.q}, request.box, map, rng, nullptr);
  }

 private:
  FiriOptions options_;
};

/// Restrictive inflation against one obstacle point, in the ellipsoid's normalised frame (the
/// ellipsoid is the unit ball, the seed segment [a, b] lies in the current polytope). Returns
/// the half-space {u : n·u <= offset}, |n| = 1, that has v on its boundary and a, b inside
/// (a = b for a point seed). Exposed for tests.
Halfspace RestrictivePlane(const Vec3& v, const Vec3& a, const Vec3& b);

}  // namespace dfsr::variants
