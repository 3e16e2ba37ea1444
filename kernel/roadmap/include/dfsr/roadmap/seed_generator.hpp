// Extension point: turns a seed point (or a seed segment) and a local box into a free convex
// polytope (the IRIS(q, bbox, M) call of the paper's Algorithm 1; the segment form is the RILS
// call of the paper's path-following use).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dfsr/geometry/polytope.hpp"
#include "dfsr/geometry/rng.hpp"
#include "dfsr/roadmap/cspace.hpp"
#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr {

struct SeedRequest {
  Vec3 seed = Vec3::Zero();  ///< A free c-space point (a voxel centre in Algorithm 1).
  Aabb box;                  ///< Local bounding box, already clipped to the map.
};

/// What the polytope must contain: the segment [a, b]; a point seed is a = b.
struct SeedShape {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();

  static SeedShape Point(const Vec3& p) { return {p, p}; }
  bool is_point() const { return a == b; }
  Vec3 Mid() const { return 0.5 * (a + b); }
};

/// A segment seed: the polytope must contain the whole segment p -> q.
struct SegmentSeedRequest {
  Vec3 p = Vec3::Zero();
  Vec3 q = Vec3::Zero();
  Aabb box;  ///< Local bounding box, already clipped to the map; holds p and q.
};

/// Contract (tested for every registered generator): the result contains the seed (the whole
/// segment for GenerateAlong), lies in the box, and meets no blocked c-space voxel's interior
/// (exact static safety); a seed in or touching (within kSegmentClearance) an obstacle gives
/// std::nullopt; deterministic for the same request and Rng state.
class SeedGenerator : public SeamVariant {
 public:
  virtual ~SeedGenerator() = default;
  SeedGenerator() = default;
  SeedGenerator(const SeedGenerator&) = delete;
  SeedGenerator& operator=(const SeedGenerator&) = delete;

  /// Validates the request (finite seed, seed in a non-degenerate box, box in the map), then
  /// runs the generator. Throws dfsr::Error on bad input; nullopt = "no polytope".
  std::optional<Polytope> Generate(const SeedRequest& request, const CspaceMap& map,
                                   Rng& rng) const;

  /// Segment form: a polytope containing the whole segment p -> q. Validates as Generate (both
  /// ends); throws dfsr::Error if the generator has no segment form (supports_segments()).
  /// nullopt if the segment meets or touches (within kSegmentClearance) a blocked voxel cube.
  /// p == q is the point form's seed (same result as Generate for generators that share the
  /// code path, which the contract test checks).
  std::optional<Polytope> GenerateAlong(const SegmentSeedRequest& request, const CspaceMap& map,
                                        Rng& rng) const;

  /// Capability flag: GenerateAlong is available.
  bool supports_segments() const { return SupportsSegments(); }

  /// m: a segment closer than this to a blocked voxel cube has no polytope (a region must
  /// separate the segment from every cube by a plane; a touching segment leaves none with
  /// an interior). Point seeds are voxel centres, always half a voxel clear.
  static constexpr double kSegmentClearance = 1e-9;

 protected:
  virtual std::optional<Polytope> DoGenerate(const SeedRequest& request, const CspaceMap& map,
                                             Rng& rng) const = 0;
  /// Overridden together with DoGenerateAlong by generators with a segment form.
  virtual bool SupportsSegments() const { return false; }
  /// Called only with a validated request whose segment is clear of every blocked cube.
  virtual std::optional<Polytope> DoGenerateAlong(const SegmentSeedRequest& request,
                                                  const CspaceMap& map, Rng& rng) const;
};

/// Exact repair used by point-obstacle generators: while some surface voxel cube in the box
/// meets the polytope's interior, add the plane through the cube's point nearest to the seed
/// shape, normal to (that point - its nearest seed point): the plane keeps the whole shape and
/// drops the cube. Terminates (each plane removes its cube for good). `cubes` are the surface
/// voxels in the box (CspaceMap::SurfaceVoxelsIn), passed in so that a generator gathers them
/// once. Returns the number of planes added. Throws dfsr::Error if the shape touches a cube
/// that meets the polytope.
int RepairStaticSafety(Polytope& poly, const SeedShape& keep, std::span<const std::uint32_t> cubes,
                       const CspaceMap& map, Rng& rng);
/// The repair's cut for a cube [lo, hi] that meets the polytope: a row (any scale) with the
/// cube on or beyond it. The overload above cuts at the cube's point nearest the seed shape.
using RepairCut = std::function<Halfspace(const Vec3& lo, const Vec3& hi)>;
/// The same repair loop with a caller's cut (FIRI cuts tangent to its ellipsoid's level sets;
/// the caller then checks that the seed stayed inside).
int RepairStaticSafety(Polytope& poly, std::span<const std::uint32_t> cubes, const CspaceMap& map,
                       Rng& rng, const RepairCut& cut);
/// Point seed, cubes gathered from the box.
int RepairStaticSafety(Polytope& poly, const Vec3& seed, const Aabb& box, const CspaceMap& map,
                       Rng& rng);

/// Closest points of the segment [a, b] and the closed box [lo, hi]: returns the box point;
/// `on_segment` gets the segment point. Exact up to rounding (the squared distance is convex
/// and piecewise quadratic in the segment parameter; every piece is minimised in closed form).
Vec3 SegmentBoxClosest(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi,
                       Vec3& on_segment);

}  // namespace dfsr
