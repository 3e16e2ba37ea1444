// Extension point: turns a seed point and a local box into a free convex polytope
// (the IRIS(q, bbox, M) call of the paper's Algorithm 1).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "dfsr/polytope.hpp"
#include "dfsr/rng.hpp"
#include "dfsr/roadmap/cspace.hpp"

namespace dfsr {

struct SeedRequest {
  Vec3 seed = Vec3::Zero();  ///< A free c-space point (a voxel centre in Algorithm 1).
  Aabb box;                  ///< Local bounding box, already clipped to the map.
};

/// Contract (tested for every registered generator): the result contains the seed, lies in
/// the box, and meets no blocked c-space voxel's interior (exact static safety); a seed inside
/// an obstacle gives std::nullopt; deterministic for the same request and Rng state.
class SeedGenerator {
 public:
  virtual ~SeedGenerator() = default;
  SeedGenerator() = default;
  SeedGenerator(const SeedGenerator&) = delete;
  SeedGenerator& operator=(const SeedGenerator&) = delete;

  /// Validates the request (finite seed, seed in a non-degenerate box, box in the map), then
  /// runs the generator. Throws dfsr::Error on bad input; nullopt = "no polytope".
  std::optional<Polytope> Generate(const SeedRequest& request, const CspaceMap& map,
                                   Rng& rng) const;

  virtual std::string spec() const = 0;

 protected:
  virtual std::optional<Polytope> DoGenerate(const SeedRequest& request, const CspaceMap& map,
                                             Rng& rng) const = 0;
};

/// Exact repair used by point-obstacle generators: while some surface voxel cube in the box
/// meets the polytope's interior, add the plane through the cube's point nearest to the seed,
/// normal to (that point - seed). Terminates (each plane removes its cube for good). Returns
/// the number of planes added.
int RepairStaticSafety(Polytope& poly, const Vec3& seed, const Aabb& box, const CspaceMap& map,
                       Rng& rng);

}  // namespace dfsr
