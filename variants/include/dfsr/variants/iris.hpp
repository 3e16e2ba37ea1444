// Seed generator "iris" (Deits & Tedrake 2015, after rdeits/iris-distro): grows an ellipsoid
// from a small sphere at the seed. Each round separates every surface voxel cube in the box
// from the ellipsoid by one plane (greedy, nearest cube first; the plane tangent to the scaled
// ellipsoid at the cube's nearest vertex, else at the cube's least-distance point), appends
// the local box, and replaces the ellipsoid by the polytope's maximum-volume inscribed one.
// Safe by construction: every surface cube lies entirely beyond one plane.
#pragma once

#include <optional>

#include "dfsr/geometry/mvie.hpp"
#include "dfsr/roadmap/seed_generator.hpp"

namespace dfsr::variants {

struct IrisOptions {
  /// Radius (m) of the starting sphere at the seed. Drake's 1e-2 (iris-distro: 1e-4): with a
  /// sphere only the cube order and the first planes depend on it, and 1e-2 m is well below
  /// the 0.1-0.2 m voxels while keeping the first ellipsoid coordinates well scaled.
  double start_radius = 1e-2;
  /// Stop when the MVIE volume grows by less than this fraction in a round (iris-distro 2e-2).
  double volume_tol = 2e-2;
  /// Rounds (planes + MVIE) at most; iris-distro's and Drake's limit of 100.
  int max_iterations = 100;
  /// Drake's guard: if a round's polytope loses the seed, return the previous round's polytope
  /// (the first round's always contains it), so the seed generator contract holds.
  bool require_seed = true;
};

struct IrisRegion {
  Polytope polytope;    ///< Separating planes, then the box rows.
  Ellipsoid ellipsoid;  ///< The last MVIE (inscribed in the last polytope computed).
  int iterations = 0;   ///< Rounds run (planes + MVIE).
};

class Iris final : public SeedGenerator {
 public:
  explicit Iris(IrisOptions options = {});
  /// The generator with its diagnostics (no input validation: use Generate for that).
  /// nullopt if the seed lies in (or on) a surface voxel cube.
  std::optional<IrisRegion> Grow(const SeedRequest& request, const CspaceMap& map) const;

 protected:
  std::optional<Polytope> DoGenerate(const SeedRequest& request, const CspaceMap& map,
                                     Rng& rng) const override;

 private:
  IrisOptions options_;
};

}  // namespace dfsr::variants
