#include "dfsr/variants/iris.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <numeric>

#include "dfsr/geometry/min_norm_point.hpp"

namespace dfsr::variants {

namespace {

// m: a cube counts as beyond a plane if its nearest point is at most this far inside (round-off
// of n·c on maps of ~100 m is ~1e-14 m; a 1e-12 m sliver of a voxel is far below the 1e-9 m³
// the safety oracle resolves).
constexpr double kSeparated = 1e-12;
// m: a least-distance point this close to the ellipsoid centre means the centre (the seed, in
// the first round) lies in or on an obstacle cube.
constexpr double kInside = 1e-9;

struct Cube {
  Vec3 centre;
  double image_dist2 = 0.0;  ///< Squared distance of its nearest vertex in ellipsoid coordinates.
  int nearest = 0;           ///< That vertex (bit k of the index: + or - h along axis k).
};

Vec3 Corner(int k) { return Vec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1); }

// min over the cube of n·x.
double CubeSupportMin(const Halfspace& p, const Vec3& c, double h) {
  return p.n.dot(c) - h * p.n.lpNorm<1>();
}

// The plane through x tangent to the ellipsoid scaled about its centre: normal C⁻¹C⁻ᵀ(x - d),
// with the free side n·y <= n·x. Unit normal.
Halfspace TangentPlane(const Mat3& q, const Vec3& d, const Vec3& x) {
  const Vec3 n = (q * (x - d)).normalized();
  return {n, n.dot(x)};
}

// One round of IRIS's separating hyperplanes; nullopt if the ellipsoid centre is in a cube.
std::optional<Polytope> SeparatingPlanes(const Ellipsoid& e, std::vector<Cube>& cubes, double h) {
  const Mat3 cinv = e.C.inverse();
  const Mat3 q = cinv * cinv.transpose();
  std::array<Vec3, 8> offset;  // Images of the vertex offsets ±h e_k.
  for (int k = 0; k < 8; ++k) offset[k] = h * (cinv * Corner(k));
  std::array<Vec3, 8> image;
  for (Cube& c : cubes) {
    const Vec3 uc = cinv * (c.centre - e.d);
    c.image_dist2 = (uc + offset[0]).squaredNorm();
    c.nearest = 0;
    for (int k = 1; k < 8; ++k)
      if (const double r = (uc + offset[k]).squaredNorm(); r < c.image_dist2)
        c.image_dist2 = r, c.nearest = k;
  }
  // Nearest first; ties by voxel order (deterministic).
  std::vector<std::uint32_t> order(cubes.size());
  std::iota(order.begin(), order.end(), 0U);
  std::ranges::stable_sort(order, [&](std::uint32_t a, std::uint32_t b) {
    return cubes[a].image_dist2 < cubes[b].image_dist2;
  });
  std::vector<std::uint8_t> alive(cubes.size(), 1);
  Polytope poly;
  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    const Cube& c = cubes[order[oi]];
    if (!alive[order[oi]]) continue;
    const Vec3 vertex = c.centre + h * Corner(c.nearest);
    if ((vertex - e.d).norm() < kInside) return std::nullopt;
    Halfspace plane = TangentPlane(q, e.d, vertex);
    if (CubeSupportMin(plane, c.centre, h) < plane.d - kSeparated) {
      // Part of the cube is on the inner side: the tangent plane at its least-distance point.
      const Vec3 uc = cinv * (c.centre - e.d);
      for (int k = 0; k < 8; ++k) image[k] = uc + offset[k];
      const MinNormPointResult m = MinNormPoint(image);
      const Vec3 x = e.C * m.point + e.d;
      if ((x - e.d).norm() < kInside) return std::nullopt;
      plane = TangentPlane(q, e.d, x);
    }
    // Exactly beyond: pull the plane back to the cube's support (a round-off-sized move).
    plane.d = std::min(plane.d, CubeSupportMin(plane, c.centre, h));
    if (plane.SignedDistance(e.d) >= -kInside) return std::nullopt;
    poly.AddUnitRow(plane);
    for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
      const std::uint32_t j = order[oj];
      if (alive[j] && CubeSupportMin(plane, cubes[j].centre, h) >= plane.d - kSeparated)
        alive[j] = 0;
    }
  }
  return poly;
}

}  // namespace

Iris::Iris(IrisOptions options) : options_(options) {
  if (!(options_.start_radius > 0.0) || !(options_.volume_tol >= 0.0) ||
      options_.max_iterations < 1)
    throw Error("Iris: start_radius must be > 0, volume_tol >= 0, max_iterations >= 1");
}

std::optional<IrisRegion> Iris::Grow(const SeedRequest& req, const CspaceMap& map) const {
  std::vector<std::uint32_t> ids;
  map.SurfaceVoxelsIn(req.box, ids);
  std::vector<Cube> cubes(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) cubes[i].centre = map.grid.VoxelCenter(ids[i]);
  const double h = 0.5 * map.grid.resolution();
  const Polytope box = Polytope::FromAabb(req.box);

  IrisRegion out;
  Ellipsoid e{options_.start_radius * Mat3::Identity(), req.seed};
  out.ellipsoid = e;
  double volume = e.Volume();
  for (int it = 1; it <= options_.max_iterations; ++it) {
    std::optional<Polytope> poly = SeparatingPlanes(e, cubes, h);
    // Later centres are strictly inside a safe polytope, so only the seed can be in a cube.
    if (!poly) {
      if (it == 1) return std::nullopt;
      break;
    }
    for (const Halfspace& r : box.rows()) poly->AddUnitRow(r);
    out.iterations = it;
    if (it > 1 && options_.require_seed && !poly->Contains(req.seed)) break;
    out.polytope = std::move(*poly);
    MvieResult m;
    try {
      m = MaximumVolumeInscribedEllipsoid(out.polytope, {}, &e);
    } catch (const Error&) {
      break;  // A polytope too thin for an ellipsoid: it is still safe and holds the seed.
    }
    e = out.ellipsoid = m.ellipsoid;
    const double grown = e.Volume();
    if ((grown - volume) / volume < options_.volume_tol) break;
    volume = grown;
  }
  return out;
}

std::optional<Polytope> Iris::DoGenerate(const SeedRequest& req, const CspaceMap& map,
                                         Rng& /*rng*/) const {
  std::optional<IrisRegion> r = Grow(req, map);
  if (!r) return std::nullopt;
  return std::move(r->polytope);
}

}  // namespace dfsr::variants
