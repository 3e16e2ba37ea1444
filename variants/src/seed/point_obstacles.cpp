#include "point_obstacles.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace dfsr::variants::detail {

void GatherObstacles(const CspaceMap& map, const Aabb& box, ObstaclePoints kind, ObstacleSet& out) {
  out.cubes.clear();
  out.points.clear();
  Index3 lo, hi;
  if (!map.VoxelRange(box, lo, hi)) return;
  const OccupancyGrid& g = map.grid;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j) {
      // x-rows are contiguous in the grid: scan the surface flags as one flat run.
      const std::size_t base = g.Index(lo.x(), j, k);
      const std::uint8_t* row = map.surface.data() + base;
      const int len = hi.x() - lo.x() + 1;
      for (int i = 0; i < len; ++i)
        if (row[i]) out.cubes.push_back(static_cast<std::uint32_t>(base + i));
    }
  const double h = 0.5 * g.resolution();
  out.points.reserve(out.cubes.size() * (kind == ObstaclePoints::kCorners ? 8 : 1));
  for (std::uint32_t idx : out.cubes) {
    const Vec3 c = g.VoxelCenter(idx);
    if (kind == ObstaclePoints::kCentres) {
      out.points.push_back(c);
      continue;
    }
    for (int k = 0; k < 8; ++k)
      out.points.emplace_back(c.x() + ((k & 1) ? h : -h), c.y() + ((k & 2) ? h : -h),
                              c.z() + ((k & 4) ? h : -h));
  }
}

void NearestFirst::Reset(std::span<const Vec3> coords, std::span<const double> keys,
                         std::span<const std::uint8_t> usable) {
  const std::size_t n = coords.size();
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  key_.resize(n);
  id_.resize(n);
  n_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!usable.empty() && !usable[i]) continue;
    x_[n_] = coords[i].x();
    y_[n_] = coords[i].y();
    z_[n_] = coords[i].z();
    key_[n_] = keys[i];
    id_[n_] = static_cast<std::uint32_t>(i);
    ++n_;
  }
  fixed_key_.clear();
  fixed_id_.clear();
  FindMin();
}

void NearestFirst::AddFixed(double key, std::uint32_t id) {
  fixed_key_.push_back(key);
  fixed_id_.push_back(id);
}

void NearestFirst::FindMin() {
  dirty_ = false;
  min_pos_ = n_;
  for (std::size_t r = 0; r < n_; ++r)
    if (min_pos_ == n_ || key_[r] < key_[min_pos_] ||
        (key_[r] == key_[min_pos_] && id_[r] < id_[min_pos_]))
      min_pos_ = r;
}

bool NearestFirst::Next(std::uint32_t& id) {
  if (dirty_) FindMin();
  std::size_t best_fixed = fixed_key_.size();
  for (std::size_t f = 0; f < fixed_key_.size(); ++f)
    if (best_fixed == fixed_key_.size() || fixed_key_[f] < fixed_key_[best_fixed] ||
        (fixed_key_[f] == fixed_key_[best_fixed] && fixed_id_[f] < fixed_id_[best_fixed]))
      best_fixed = f;
  const bool have_point = min_pos_ < n_;
  const bool have_fixed = best_fixed < fixed_key_.size();
  if (!have_point && !have_fixed) return false;
  const bool fixed_first =
      have_fixed &&
      (!have_point || fixed_key_[best_fixed] < key_[min_pos_] ||
       (fixed_key_[best_fixed] == key_[min_pos_] && fixed_id_[best_fixed] < id_[min_pos_]));
  if (fixed_first) {
    id = fixed_id_[best_fixed];
    fixed_key_.erase(fixed_key_.begin() + static_cast<std::ptrdiff_t>(best_fixed));
    fixed_id_.erase(fixed_id_.begin() + static_cast<std::ptrdiff_t>(best_fixed));
    return true;
  }
  id = id_[min_pos_];
  // Swap-remove (order is irrelevant: selection is by (key, id)), then the next minimum.
  --n_;
  x_[min_pos_] = x_[n_];
  y_[min_pos_] = y_[n_];
  z_[min_pos_] = z_[n_];
  key_[min_pos_] = key_[n_];
  id_[min_pos_] = id_[n_];
  dirty_ = true;  // The next Discard finds the new minimum in its pass; else Next does.
  return true;
}

void NearestFirst::Discard(const Halfspace& h, double tol) {
  const double nx = h.n.x(), ny = h.n.y(), nz = h.n.z(), lim = h.d - tol;
  std::size_t w = 0;
  double best_key = std::numeric_limits<double>::infinity();
  std::uint32_t best_id = std::numeric_limits<std::uint32_t>::max();
  min_pos_ = 0;
  for (std::size_t r = 0; r < n_; ++r) {
    if (nx * x_[r] + ny * y_[r] + nz * z_[r] >= lim) continue;  // On or beyond: dropped.
    const double k = key_[r];
    const std::uint32_t i = id_[r];
    x_[w] = x_[r];
    y_[w] = y_[r];
    z_[w] = z_[r];
    key_[w] = k;
    id_[w] = i;
    if (k < best_key || (k == best_key && i < best_id)) {  // The survivors' minimum, same pass.
      best_key = k;
      best_id = i;
      min_pos_ = w;
    }
    ++w;
  }
  n_ = w;
  if (n_ == 0) min_pos_ = 0;
  dirty_ = false;
}

void TangentPlanes(const Mat3& cinv, const Vec3& centre, std::span<const Vec3> points,
                   const SeedShape& keep, NearestFirst& nf, std::vector<double>& keys,
                   Polytope& poly) {
  constexpr double kOnPlane = 1e-10;  // m: DecompUtil's inside-test tolerance.
  keys.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    keys[i] = (cinv * (points[i] - centre)).squaredNorm();
  nf.Reset(points, keys);
  std::uint32_t i = 0;
  while (nf.Next(i)) {
    const Vec3 w = cinv.transpose() * (cinv * (points[i] - centre));
    const double len = w.norm();
    if (len < 1e-12) continue;  // A point at the centre: no tangent plane; left to the repair.
    // Raised to the shape: only round-off, or a point left inside a floored segment ellipsoid.
    const double off = std::max({w.dot(points[i]), w.dot(keep.a), w.dot(keep.b)}) / len;
    const Halfspace plane{w / len, off};
    poly.AddUnitRow(plane);
    nf.Discard(plane, kOnPlane);
  }
}

Mat3 SegmentEllipsoid(const Vec3& a, const Vec3& b, std::span<const Vec3> points, Mat3& c) {
  constexpr double kInside = 1e-10;  // Strictly inside: metric below 1 - this (DecompUtil's).
  const double f = 0.5 * (b - a).norm();
  const Vec3 mid = 0.5 * (a + b);
  const Vec3 e1 = (b - a).normalized();
  // Any frame completing e1; the roll below turns it about e1.
  const int least = e1.cwiseAbs().minCoeff() == std::abs(e1.x())   ? 0
                    : e1.cwiseAbs().minCoeff() == std::abs(e1.y()) ? 1
                                                                   : 2;
  const Vec3 e2 = e1.cross(Vec3::Unit(least)).normalized();
  const Vec3 e3 = e1.cross(e2);
  // Points in the base frame (along, across1, across2); the roll angle mixes the last two.
  std::vector<Vec3> p(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 v = points[i] - mid;
    p[i] = Vec3(e1.dot(v), e2.dot(v), e3.dot(v));
  }
  double cr = 1.0, sr = 0.0;  // cos, sin of the roll.
  Vec3 r(f, f, f);            // Semi-axes along e1, rolled e2, rolled e3.
  // A short axis below this fraction of the half-length is floored: a point that close to the
  // segment would make the frame singular; the planes and the repair still keep the segment.
  const double floor = 1e-6 * f;
  const auto local = [&](const Vec3& q) {
    return Vec3(q.x(), cr * q.y() + sr * q.z(), -sr * q.y() + cr * q.z());
  };
  const auto metric = [&](const Vec3& l) {
    return (l.x() / r.x()) * (l.x() / r.x()) + (l.y() / r.y()) * (l.y() / r.y()) +
           (l.z() / r.z()) * (l.z() / r.z());
  };
  // The nearest point strictly inside (smallest metric), or none.
  const auto nearest_inside = [&](Vec3& l) {
    double best = 1.0 - kInside;
    bool found = false;
    for (const Vec3& q : p) {
      const Vec3 lq = local(q);
      if (const double m = metric(lq); m < best) {
        best = m;
        l = lq;
        found = true;
      }
    }
    return found;
  };
  Vec3 l;
  // Phase 1: a spheroid (r.y = r.z) about the segment; roll so the point lies in the (e1, e2)
  // plane, then shrink both short axes until it is on the boundary.
  while (nearest_inside(l)) {
    const double roll = std::atan2(l.z(), l.y());
    const double c0 = cr, s0 = sr;
    cr = c0 * std::cos(roll) - s0 * std::sin(roll);
    sr = s0 * std::cos(roll) + c0 * std::sin(roll);
    const double across = std::hypot(l.y(), l.z());
    const double along = 1.0 - (l.x() / r.x()) * (l.x() / r.x());
    const double shrunk = across / std::sqrt(std::max(along, 1e-300));
    r.y() = r.z() = std::max(shrunk, floor);
    if (shrunk < floor) break;
  }
  // Phase 2: the third axis regrown to the half-length, then shrunk the same way.
  r.z() = std::max(r.z(), f);
  while (nearest_inside(l)) {
    const double rest = 1.0 - (l.x() / r.x()) * (l.x() / r.x()) - (l.y() / r.y()) * (l.y() / r.y());
    const double shrunk = std::abs(l.z()) / std::sqrt(std::max(rest, 1e-300));
    r.z() = std::max(shrunk, floor);
    if (shrunk < floor) break;
  }
  Mat3 rot;
  rot.col(0) = e1;
  rot.col(1) = cr * e2 + sr * e3;
  rot.col(2) = -sr * e2 + cr * e3;
  c = rot * r.asDiagonal() * rot.transpose();
  return rot * r.cwiseInverse().asDiagonal() * rot.transpose();
}

}  // namespace dfsr::variants::detail
