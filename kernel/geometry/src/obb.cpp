#include "dfsr/geometry/obb.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <sstream>

namespace dfsr {

namespace {
// Orthonormality tolerance of Obb::rotation (max entry of |R^T R - I|).
constexpr double kOrthonormalTol = 1e-6;
}  // namespace

Obb Obb::FromYaw(const Vec3& center, double yaw, const Vec3& half) {
  Obb b;
  b.center = center;
  b.rotation = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  b.half = half;
  return b;
}

void Obb::Validate() const {
  if (!center.allFinite()) throw Error("Obb: centre is not finite (NaN or inf)");
  if (!rotation.allFinite()) throw Error("Obb: rotation is not finite (NaN or inf)");
  const double err = (rotation.transpose() * rotation - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(err <= kOrthonormalTol)) {
    std::ostringstream msg;
    msg << "Obb: rotation is not orthonormal (max |R^T R - I| = " << err << " > " << kOrthonormalTol
        << ")";
    throw Error(msg.str());
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(half[a]) || !(half[a] > 0.0)) {
      std::ostringstream msg;
      msg << "Obb: half-extent " << a << " = " << half[a] << " must be finite and > 0";
      throw Error(msg.str());
    }
  }
}

Obb Obb::Inflated(double r) const {
  if (!std::isfinite(r) || r < 0.0) {
    std::ostringstream msg;
    msg << "Obb::Inflated: radius " << r << " must be finite and >= 0";
    throw Error(msg.str());
  }
  Obb b = *this;
  b.half.array() += r;
  return b;
}

std::array<Halfspace, 6> Obb::Faces() const {
  std::array<Halfspace, 6> f;
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 n = rotation.col(axis);
    f[static_cast<std::size_t>(2 * axis)] = {n, n.dot(center) + half[axis]};
    f[static_cast<std::size_t>(2 * axis + 1)] = {-n, -n.dot(center) + half[axis]};
  }
  return f;
}

Polytope Obb::AsPolytope() const {
  Polytope p;
  p.Reserve(6);
  for (const Halfspace& h : Faces()) p.AddUnitRow(h);
  return p;
}

namespace {
// The box is the intersection of its face rows, R^T (x - c) = +-half: its vertices are
// c + R^-T (+-half). For an exactly orthonormal R that is c + R (+-half); for one Validate
// accepts (|R^T R - I| up to 1e-6) c + R (+-half) would sit up to 1e-6 * half inside the faces,
// and a piece meeting the box there would be taken as separated from it by the corners.
Mat3 VertexFrame(const Mat3& rotation) { return rotation.transpose().inverse(); }
}  // namespace

std::array<Vec3, 8> Obb::Corners() const {
  // Corner i takes +half along axis a when bit a of i is set.
  const Mat3 frame = VertexFrame(rotation);
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    Vec3 local;
    for (int a = 0; a < 3; ++a) local[a] = ((i >> a) & 1) != 0 ? half[a] : -half[a];
    c[static_cast<std::size_t>(i)] = center + frame * local;
  }
  return c;
}

Aabb Obb::Bounds() const {
  const Vec3 ext = VertexFrame(rotation).cwiseAbs() * half;
  return {center - ext, center + ext};
}

bool Obb::Contains(const Vec3& p, double tol) const {
  const Vec3 local = rotation.transpose() * (p - center);
  return (local.cwiseAbs().array() <= half.array() + tol).all();
}

}  // namespace dfsr
