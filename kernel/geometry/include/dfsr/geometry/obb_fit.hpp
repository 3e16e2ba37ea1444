// An obstacle as a depth sensor sees it, and the box the paper fits to it: a cloud of points
// on a box's surface, and an OBB fitted to a point cloud by principal component analysis (the
// paper's OBB reference: axes from the cloud's covariance, extents from the points' min/max
// along them).
#pragma once

#include <span>
#include <vector>

#include "dfsr/geometry/obb.hpp"

namespace dfsr {

/// Points on the six faces of `box`, each face on a grid of spacing at most `spacing` (m)
/// along its two axes that includes the face's edges, so the 8 corners are in the cloud.
/// Throws dfsr::Error for a bad box or a spacing that is not finite and > 0.
std::vector<Vec3> SurfaceCloud(const Obb& box, double spacing);

/// The OBB of a cloud by PCA: its axes are the eigenvectors of the points' covariance (a
/// right-handed rotation), its extents the points' min and max along each axis, so it
/// contains every point (and so the convex hull of the points: with SurfaceCloud, the whole
/// box it came from). An axis with no spread gets half-extent `min_half` (m), so the result is
/// a valid Obb. Throws dfsr::Error for an empty cloud or a non-finite point.
Obb FitObbPca(std::span<const Vec3> points, double min_half = 1e-6);

}  // namespace dfsr
