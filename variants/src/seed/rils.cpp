#include "dfsr/variants/rils.hpp"

#include "point_obstacles.hpp"

namespace dfsr::variants {
namespace {

// Buffers reused across calls (generators are const and may run on several threads).
struct Workspace {
  detail::ObstacleSet obstacles;
  detail::NearestFirst nearest;
  std::vector<double> keys;
};

Workspace& LocalWorkspace() {
  thread_local Workspace ws;
  return ws;
}

// m: shorter segments are points for the ellipsoid (its frame would be singular); the planes
// still keep both ends.
constexpr double kShortSegment = 1e-9;

}  // namespace

std::optional<Polytope> Rils::Decompose(const SeedShape& shape, const Aabb& box,
                                        const CspaceMap& map, Rng& rng) const {
  Workspace& ws = LocalWorkspace();
  detail::GatherObstacles(map, box, options_.points, ws.obstacles);
  // The ellipsoid: for a point any sphere at it (the tangent planes and their order do not
  // depend on the radius); for a segment DecompUtil's ellipsoid grown along it.
  Mat3 cinv = Mat3::Identity();
  if ((shape.b - shape.a).norm() > kShortSegment) {
    Mat3 c;
    cinv = detail::SegmentEllipsoid(shape.a, shape.b, ws.obstacles.points, c);
  }
  Polytope poly;
  detail::TangentPlanes(cinv, shape.Mid(), ws.obstacles.points, shape, ws.nearest, ws.keys, poly);
  const Polytope box_rows = Polytope::FromAabb(box);
  for (const Halfspace& r : box_rows.rows()) poly.AddUnitRow(r);
  if (options_.repair) RepairStaticSafety(poly, shape, ws.obstacles.cubes, map, rng);
  return poly;
}

}  // namespace dfsr::variants
