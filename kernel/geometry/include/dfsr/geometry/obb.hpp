// Oriented bounding box: centre, rotation (columns are the box axes), half-extents.
#pragma once

#include <array>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/geometry/polytope.hpp"

namespace dfsr {

struct Obb {
  Vec3 center = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();  ///< Orthonormal; column a is box axis a.
  Vec3 half = Vec3::Constant(0.5);   ///< Half-extents (m), each > 0.

  /// Box with yaw (rotation about z) only, the usual pose of ground vehicles and pillars.
  static Obb FromYaw(const Vec3& center, double yaw, const Vec3& half);

  /// Throws dfsr::Error naming the problem if non-finite, non-orthonormal or not positive size.
  void Validate() const;

  /// Half-extents grown by r (a box, which contains the Minkowski sum with a ball of radius r).
  Obb Inflated(double r) const;

  /// Face k (k = 2*axis + s, s = 0 for +axis, 1 for -axis) as n·x <= d: the box is the
  /// intersection of the six. Opposite faces are k and k^1.
  std::array<Halfspace, 6> Faces() const;
  Polytope AsPolytope() const;
  /// The vertices of the box the six faces bound, c + R^-T (+-half) (c + R (+-half) for an
  /// exactly orthonormal R): consistent with Faces() for every rotation Validate accepts.
  std::array<Vec3, 8> Corners() const;
  /// The axis-aligned bounds of Corners().
  Aabb Bounds() const;
  bool Contains(const Vec3& p, double tol = 0.0) const;
};

}  // namespace dfsr
