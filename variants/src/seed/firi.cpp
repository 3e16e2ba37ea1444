#include "dfsr/variants/firi.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <numeric>

#include "dfsr/geometry/min_norm_point.hpp"
#include "point_obstacles.hpp"

namespace dfsr::variants {
namespace {

constexpr double kOnPlane = 1e-10;  // Normalised units: the inside-test tolerance of rils.
constexpr double kCut = 1e-12;      // Normalised units: a seed this far beyond counts as inside.
constexpr double kTiny = 1e-12;     // Normalised units: shorter vectors are degenerate.

bool CutsOff(const Halfspace& h, const Vec3& x) { return h.SignedDistance(x) > kCut; }

// Buffers reused across calls (generators are const and may run on several threads).
struct Workspace {
  detail::ObstacleSet obstacles;
  detail::NearestFirst nearest;
  std::vector<Vec3> u;
  std::vector<Halfspace> planes;
  std::vector<double> key;
  std::vector<std::uint8_t> usable;
};

Workspace& LocalWorkspace() {
  thread_local Workspace ws;
  return ws;
}

// The greedy pass of one inflation. Ellipsoid frame: u = C⁻¹(x - c).
Polytope Inflate(const Ellipsoid& e, const Polytope& box, const SeedShape& shape, Workspace& ws,
                 int& point_planes) {
  const std::vector<Vec3>& points = ws.obstacles.points;
  const Mat3 cinv = e.C.inverse();  // C is SPD and 3x3: the explicit inverse is exact enough.
  const Vec3 sa = cinv * (shape.a - e.d);
  const Vec3 sb = shape.is_point() ? sa : Vec3(cinv * (shape.b - e.d));
  const std::size_t n = points.size();
  ws.u.resize(n);
  ws.planes.resize(n);
  ws.key.resize(n);
  ws.usable.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    ws.u[i] = cinv * (points[i] - e.d);
    if (ws.u[i].norm() < kTiny) {  // Only if a point sits at the centre: left to the repair.
      ws.usable[i] = 0;
      ws.key[i] = 0;
      continue;
    }
    ws.planes[i] = RestrictivePlane(ws.u[i], sa, sb);
    ws.key[i] = ws.planes[i].d;
  }
  ws.nearest.Reset(ws.u, ws.key, ws.usable);
  // Box rows n·x <= d read (C n)·u <= d - n·c in the frame; their distance is the key.
  std::array<Halfspace, 6> box_u;
  for (std::size_t j = 0; j < box.size(); ++j) {
    const Halfspace& r = box.row(j);
    const Vec3 cn = e.C.transpose() * r.n;
    const double len = cn.norm();
    box_u[j] = {cn / len, (r.d - r.n.dot(e.d)) / len};
    ws.nearest.AddFixed(box_u[j].d, static_cast<std::uint32_t>(n + j));
  }
  Polytope poly;
  point_planes = 0;
  std::uint32_t i = 0;
  while (ws.nearest.Next(i)) {
    const Halfspace* h = nullptr;
    if (i >= n) {  // Box rows are always kept, exactly as given (the result stays in the box).
      poly.AddUnitRow(box.row(i - n));
      h = &box_u[i - n];
    } else {
      // Back to the world: a·C⁻¹(x - c) <= o is (C⁻ᵀa)·x <= (C⁻ᵀa)·v, v on the plane. The max
      // with the seed shape only absorbs round-off (the plane keeps it by construction).
      const Vec3 nw = cinv.transpose() * ws.planes[i].n;
      poly.AddRow(nw, std::max({nw.dot(points[i]), nw.dot(shape.a), nw.dot(shape.b)}));
      ++point_planes;
      h = &ws.planes[i];
    }
    ws.nearest.Discard(*h, kOnPlane);  // Drop points on or beyond the new plane.
  }
  return poly;
}

// The repair cut in FIRI's own geometry: the plane tangent to the ellipsoid's scaled level set
// at the cube's nearest point in the ellipsoid metric (the min-norm point of the cube's image in
// the frame u = C⁻¹(x - c)), as FIRI's and IRIS's planes are. Measured on the cluster benchmark
// (500 seeds): volume >= rils on 86 % of seeds, against 69 % for Euclidean cuts about the
// ellipsoid centre.
RepairCut MetricCut(const Ellipsoid& e) {
  const Mat3 cinv = e.C.inverse();
  return [cinv, e](const Vec3& lo, const Vec3& hi) {
    std::array<Vec3, 8> image;
    for (int k = 0; k < 8; ++k)
      image[k] = cinv * (Vec3((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                              (k & 4) ? hi.z() : lo.z()) -
                         e.d);
    const Vec3 m = MinNormPoint(image).point;
    if (m.norm() < kTiny) throw Error("firi: the ellipsoid centre lies in an obstacle cube");
    const Vec3 n = cinv.transpose() * m;  // World normal of the frame plane m·u <= |m|².
    return Halfspace{n, n.dot(e.C * m + e.d)};
  };
}

}  // namespace

// Restrictive inflation = the T-RO paper's small QP per point, solved in closed form. In the
// frame, a half-space containing the origin is {u : w·u <= 1}; its distance from the origin is
// 1/|w|. The widest one with v outside and the seed inside solves
//   min |w|²  s.t.  w·v >= 1,  w·a <= 1  (and w·b <= 1).
// Without the seed constraint: w = v/|v|², the plane through v tangent to the sphere |u| = |v|
// (FIRI's plain step). It keeps a iff v·a <= |v|². Otherwise the seed constraint is active,
// and for a point seed (a = b) KKT gives w = λv - μa with both constraints tight, λ, μ >= 0:
// the plane holds both v and a, and it is the one of that pencil farthest from the origin,
// i.e. normal to the foot p of the perpendicular from the origin to the line (a, v):
//   p = a - (a·e/|e|²) e, e = v - a;  plane p·u <= |p|.
// With A = |v|², B = v·a, S = |a|² the Gram system gives μ = (B - A)/(AS - B²) >= 0 iff
// B >= A (the trigger), and λ = (S - B)/(AS - B²) >= 0 since B > A and B > S together would
// break Cauchy-Schwarz: the closed form is the QP's optimum. (The plane through v normal to a
// never works here: it keeps a iff S <= B, which the same argument rules out.) The seed ends on
// the boundary, which the containment tolerance accepts. For a segment, if b is still cut off,
// the plane through a, b and v (the notes' third case).
Halfspace RestrictivePlane(const Vec3& v, const Vec3& a, const Vec3& b) {
  const double len = v.norm();
  Halfspace h{v / len, len};
  if (!CutsOff(h, a) && !CutsOff(h, b)) return h;
  const Vec3& s = CutsOff(h, a) ? a : b;
  const Vec3 e = v - s;
  const double e2 = e.squaredNorm();
  if (e2 > kTiny * kTiny) {
    const Vec3 p = s - (s.dot(e) / e2) * e;
    const double pl = p.norm();
    if (pl > kTiny) {
      h = {p / pl, pl};
      if (!CutsOff(h, a) && !CutsOff(h, b)) return h;
    }
  }
  Vec3 nrm = (b - a).cross(v - a);
  if (nrm.norm() > kTiny) {
    nrm.normalize();
    const double off = nrm.dot(v);
    return off >= 0 ? Halfspace{nrm, off} : Halfspace{-nrm, -off};
  }
  // Degenerate (v between the origin and the seed on one line): no plane keeps both the origin
  // and the seed; keep the seed, v on the boundary.
  if (e2 <= kTiny * kTiny) return {v / len, len};  // v at the seed: nothing to separate.
  return {e / std::sqrt(e2), e.dot(v) / std::sqrt(e2)};
}

Firi::Firi(FiriOptions options) : options_(options) {
  if (options_.max_iterations < 1 || options_.iterations < 1)
    throw Error("firi: iterations and max_iterations must be at least 1");
  if (!(options_.volume_tol >= 0)) throw Error("firi: volume_tol must be non-negative");
}

std::optional<Polytope> Firi::Run(const SeedRequest& req, const CspaceMap& map, Rng& rng,
                                  FiriTrace* trace) const {
  return Grow(SeedShape::Point(req.seed), req.box, map, rng, trace);
}

std::optional<Polytope> Firi::Grow(const SeedShape& shape, const Aabb& box_aabb,
                                   const CspaceMap& map, Rng& rng, FiriTrace* trace) const {
  Workspace& ws = LocalWorkspace();
  detail::GatherObstacles(map, box_aabb, options_.points, ws.obstacles);
  if (shape.is_point())
    for (const Vec3& p : ws.obstacles.points)
      if ((p - shape.a).squaredNorm() < kTiny * kTiny) return std::nullopt;  // Seed on a point.
  const Polytope box = Polytope::FromAabb(box_aabb);
  if (ws.obstacles.points.empty()) return box;  // Nothing to avoid (GCOPTER's crashes here).

  // Start: a ball at the seed (the segment's midpoint). Its radius does not matter: the first
  // round's planes (through each point, normal to point - seed: the rils planes) and their
  // order scale with it alike. Half a voxel just keeps the frame's numbers near 1.
  Ellipsoid ell;
  ell.C = Mat3::Identity() * (0.5 * map.grid.resolution());
  ell.d = shape.Mid();
  MvieOptions mvie;
  mvie.gap_tolerance = 1e-3;   // A 0.1 % volume error: well below the 2 % stopping test.
  mvie.assume_bounded = true;  // The box rows are always in: skip the LPs (warm start inside).
  const bool fixed = options_.mode == FiriOptions::Mode::kFixed;
  const int rounds = fixed ? options_.iterations : options_.max_iterations;
  Polytope poly;
  for (int k = 1; k <= rounds; ++k) {
    int point_planes = 0;
    poly = Inflate(ell, box, shape, ws, point_planes);
    if (trace) ++trace->inflations;
    // No point plane: the polytope is the box, and every later round gives the box again.
    if (point_planes == 0 || k == rounds) break;
    MvieResult r;
    try {
      r = MaximumVolumeInscribedEllipsoid(poly, mvie, &ell);
    } catch (const Error&) {
      break;  // Too thin for an ellipsoid: keep the polytope we have.
    }
    const double v = r.ellipsoid.Volume();
    if (trace) {
      ++trace->mvies;
      trace->volumes.push_back(v);
    }
    // The first MVIE is compared with nothing: the start ball is arbitrary.
    const bool converged = !fixed && k >= 2 && v < (1.0 + options_.volume_tol) * ell.Volume();
    ell = r.ellipsoid;
    if (converged) break;
  }
  if (options_.repair) {
    // Fallbacks: cuts normal to (cube point - centre). Centred on the ellipsoid they
    // follow the region FIRI grew; centred on the seed shape (the fallback, if that cuts the
    // shape off) they trim the far end of a region that grew away from it.
    // The midpoint is a second try: halfway, the cuts still follow the region mostly.
    const auto keeps = [&](const Polytope& p) {
      return p.Contains(shape.a) && p.Contains(shape.b);
    };
    bool ok = false;
    try {  // First FIRI's own metric; kept if the seed shape stays inside.
      Polytope cut = poly;
      RepairStaticSafety(cut, ws.obstacles.cubes, map, rng, MetricCut(ell));
      if (keeps(cut)) {
        poly = std::move(cut);
        ok = true;
      }
    } catch (const Error&) {  // The ellipsoid centre lies in an obstacle cube.
    }
    for (const double w : {1.0, 0.5}) {
      if (ok) break;
      const Vec3 centre = shape.Mid() + w * (ell.d - shape.Mid());
      if ((centre - shape.Mid()).norm() < 1e-9) break;
      Polytope centred = poly;
      try {
        RepairStaticSafety(centred, SeedShape::Point(centre), ws.obstacles.cubes, map, rng);
      } catch (const Error&) {  // The centre lies in an obstacle cube.
        continue;
      }
      if (keeps(centred)) {
        poly = std::move(centred);
        ok = true;
        break;
      }
    }
    if (!ok) RepairStaticSafety(poly, shape, ws.obstacles.cubes, map, rng);
  }
  return poly;
}

}  // namespace dfsr::variants
