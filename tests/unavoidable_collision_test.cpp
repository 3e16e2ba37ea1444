// The unavoidability certificate (bench/unavoidable_collision.hpp): certified where no escape
// exists (a box faster than v_max closing a dead end), not where one does (a slow box in the
// open), and sound against a brute-force search for escapes on random small scenes that shares
// no code with it (its own contact test, its own trajectories).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dfsr/bench/unavoidable_collision.hpp"

namespace dfsr::bench {
namespace {

constexpr double kRadius = 0.2, kSpeed = 1.0, kRes = 0.2;

// A box moving at constant velocity.
struct MovingBox {
  Vec3 center0, velocity, half;
  Obb At(double t) const {
    Obb b;
    b.center = center0 + velocity * t;
    b.half = half;
    return b;
  }
};

ContactGeometry Geometry(const OccupancyGrid& map, const std::vector<MovingBox>& boxes) {
  ContactGeometry g;
  g.map = &map;
  g.robot_radius = kRadius;
  g.max_speed = kSpeed;
  g.boxes_at = [boxes](double t, std::vector<Obb>& out) {
    out.clear();
    for (const MovingBox& b : boxes) out.push_back(b.At(t));
  };
  return g;
}

// x in [0, 6], y and z in [0, 1.4]: everything blocked but a corridor of 3 x 3 voxels along x
// (the robot's centre free in y, z in [0.6, 0.8]) that ends at x = 5.6 (centre free to 5.4).
OccupancyGrid DeadEndCorridor() {
  OccupancyGrid g(Index3(30, 7, 7), Vec3::Zero(), kRes, Cell::kOccupied);
  for (int i = 0; i < 28; ++i)
    for (int j = 2; j <= 4; ++j)
      for (int k = 2; k <= 4; ++k) g.set(i, j, k, Cell::kFree);
  return g;
}

TEST(UnavoidableCollision, ABoxFasterThanTheRobotClosingADeadEndIsCertified) {
  const OccupancyGrid map = DeadEndCorridor();
  // Fills the corridor's section; its face + r reaches x = 1.5 + 2t: a robot standing at 4.4
  // is met at 1.45 s; fleeing to the end (5.4) only lasts until 1.95 s.
  const std::vector<MovingBox> boxes = {
      {Vec3(1.0, 0.7, 0.7), Vec3(2.0, 0, 0), Vec3(0.3, 0.5, 0.5)}};
  const ContactGeometry g = Geometry(map, boxes);
  const double tc = 1.45;
  EXPECT_TRUE(CertifyUnavoidable(g, Vec3(4.4, 0.7, 0.7), tc - 1.0, tc));
  const double from = UnavoidableFrom(
      g, [](double) { return Vec3(4.4, 0.7, 0.7); }, tc);
  EXPECT_DOUBLE_EQ(from, 1.0);  // Every rung up to t_c (1.45 s); 2 s is before the start.
  // The same box stopped at 1.6 s (its face + r at 4.7): the robot waits at the dead end.
  ContactGeometry stops = Geometry(map, {});
  stops.boxes_at = [&](double t, std::vector<Obb>& out) {
    out.assign(1, boxes.front().At(std::min(t, 1.6)));
  };
  EXPECT_FALSE(CertifyUnavoidable(stops, Vec3(4.4, 0.7, 0.7), tc - 1.0, tc));
}

TEST(UnavoidableCollision, ASlowBoxInTheOpenIsNotCertified) {
  const OccupancyGrid map(Index3(30, 30, 15), Vec3::Zero(), kRes);  // 6 x 6 x 3 m, free.
  // 0.5 m/s toward a robot standing at (3, 3, 1.5): met at 2 s, but it can step aside.
  const std::vector<MovingBox> boxes = {
      {Vec3(1.5, 3.0, 1.5), Vec3(0.5, 0, 0), Vec3(0.3, 0.3, 0.3)}};
  const ContactGeometry g = Geometry(map, boxes);
  EXPECT_EQ(UnavoidableFrom(
                g, [](double) { return Vec3(3.0, 3.0, 1.5); }, 2.0),
            0.0);
  // The same box at 3 m/s from 2.5 m away is still escaped sideways (0.5 m of box + r to
  // clear in 0.8 s at 1 m/s) from 0.5 s back, but not from 0.1 s back (0.1 m in 0.1 s).
  const std::vector<MovingBox> fast = {
      {Vec3(-3.0, 3.0, 1.5), Vec3(3.0, 0, 0), Vec3(0.3, 0.3, 0.3)}};
  const ContactGeometry f = Geometry(map, fast);
  const double tc = (3.0 - 0.5 + 3.0) / 3.0;  // Face + r at 3.0.
  EXPECT_FALSE(CertifyUnavoidable(f, Vec3(3.0, 3.0, 1.5), tc - 0.5, tc));
  EXPECT_TRUE(CertifyUnavoidable(f, Vec3(3.0, 3.0, 1.5), tc - 0.1, tc));
}

TEST(UnavoidableCollision, TheEscapeSearchFindsTheWayOutOnlyWhereThereIsOne) {
  auto contact_of = [](const OccupancyGrid& map, const std::vector<MovingBox>& boxes) {
    std::vector<Vec3> blocked;
    for (int k = 0; k < map.dims().z(); ++k)
      for (int j = 0; j < map.dims().y(); ++j)
        for (int i = 0; i < map.dims().x(); ++i)
          if (map.IsBlocked(i, j, k)) blocked.push_back(Vec3(i, j, k) * kRes);
    return [&map, boxes, blocked](const Vec3& p, double t) {
      const Vec3 lo = map.origin(), hi = lo + map.dims().cast<double>() * map.resolution();
      for (int a = 0; a < 3; ++a)
        if (p[a] < lo[a] || p[a] > hi[a]) return true;
      for (const Vec3& vlo : blocked)
        if ((p - p.cwiseMax(vlo).cwiseMin(vlo + Vec3::Constant(kRes))).norm() < kRadius)
          return true;
      for (const MovingBox& b : boxes)
        if (((p - b.At(t).center).cwiseAbs() - b.half).cwiseMax(0.0).norm() < kRadius) return true;
      return false;
    };
  };
  // The slow box in the open: a way out from the shortest look-back, from rest, at 3 m/s².
  const OccupancyGrid open(Index3(30, 30, 15), Vec3::Zero(), kRes);
  const std::vector<MovingBox> slow = {{Vec3(1.5, 3.0, 1.5), Vec3(0.5, 0, 0), Vec3(0.3, 0.3, 0.3)}};
  auto still = [](double) { return RobotState{Vec3(3.0, 3.0, 1.5), Vec3::Zero()}; };
  EXPECT_DOUBLE_EQ(EscapableFrom(contact_of(open, slow), kSpeed, 3.0, still, 2.0), 0.1);
  // The dead end the certificate proves: no way out from any look-back.
  const OccupancyGrid corridor = DeadEndCorridor();
  const std::vector<MovingBox> fast = {{Vec3(1.0, 0.7, 0.7), Vec3(2.0, 0, 0), Vec3(0.3, 0.5, 0.5)}};
  auto in_corridor = [](double) { return RobotState{Vec3(4.4, 0.7, 0.7), Vec3::Zero()}; };
  EXPECT_EQ(EscapableFrom(contact_of(corridor, fast), kSpeed, 1e9, in_corridor, 1.45), 0.0);
}

TEST(UnavoidableCollision, BadInputIsRefused) {
  const OccupancyGrid map(Index3(5, 5, 5), Vec3::Zero(), kRes);
  ContactGeometry g = Geometry(map, {});
  EXPECT_THROW(CertifyUnavoidable(g, Vec3(0.5, 0.5, 0.5), 1.0, 0.5), Error);
  g.max_speed = 0.0;
  EXPECT_THROW(CertifyUnavoidable(g, Vec3(0.5, 0.5, 0.5), 0.0, 0.5), Error);
  g.max_speed = 1.0;
  g.map = nullptr;
  EXPECT_THROW(CertifyUnavoidable(g, Vec3(0.5, 0.5, 0.5), 0.0, 0.5), Error);
  // A start outside the map: no claim.
  g.map = &map;
  EXPECT_FALSE(CertifyUnavoidable(g, Vec3(-1, 0.5, 0.5), 0.0, 0.5));
}

// The brute force's own contact test: the robot sphere meets a blocked voxel (every one of
// `blocked`, the voxels' lower corners) or leaves the map, or its centre is closer than r to
// a box.
bool InContact(const OccupancyGrid& map, const std::vector<Vec3>& blocked,
               const std::vector<MovingBox>& boxes, const Vec3& p, double t) {
  const Vec3 lo = map.origin(), hi = lo + map.dims().cast<double>() * map.resolution();
  for (int a = 0; a < 3; ++a)
    if (p[a] < lo[a] || p[a] > hi[a]) return true;
  for (const Vec3& vlo : blocked) {
    const Vec3 q = p.cwiseMax(vlo).cwiseMin(vlo + Vec3::Constant(map.resolution()));
    if ((p - q).norm() < kRadius) return true;
  }
  for (const MovingBox& b : boxes) {
    const Vec3 d = p - (b.center0 + b.velocity * t);  // Axis-aligned boxes.
    const Vec3 out = (d.cwiseAbs() - b.half).cwiseMax(0.0);
    if (out.norm() < kRadius) return true;
  }
  return false;
}

// A trajectory that escapes: no contact at any of its samples in (t0, t_end].
bool Escapes(const OccupancyGrid& map, const std::vector<Vec3>& blocked,
             const std::vector<MovingBox>& boxes, const Vec3& p0, double t0, double t_end,
             const Vec3& v1, double switch_s, const Vec3& v2) {
  const double ds = 0.002;
  for (double t = t0 + ds; t <= t_end + 1e-12; t += ds) {
    const double a = std::min(t - t0, switch_s), b = std::max(0.0, t - t0 - switch_s);
    if (InContact(map, blocked, boxes, p0 + v1 * a + v2 * b, t)) return false;
  }
  return true;
}

TEST(UnavoidableCollision, NoSampledEscapeExistsWhereItCertifies) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> dirs;  // 98 directions on the sphere and standing still.
  for (int i = 0; i < 14; ++i)
    for (int j = 0; j < 7; ++j) {
      const double az = 2 * M_PI * i / 14, el = M_PI * (j + 0.5) / 7 - M_PI / 2;
      dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  dirs.push_back(Vec3::Zero());
  int certified = 0, escaped_uncertified = 0;
  UnavoidableCollisionOptions opt;
  opt.horizon_s = 0.3;
  for (int trial = 0; trial < 300; ++trial) {
    // A 2 x 2 x 1.2 m room with a few blocked voxels and three boxes closing on the robot.
    OccupancyGrid map(Index3(10, 10, 6), Vec3::Zero(), kRes);
    std::vector<Vec3> blocked;
    for (int n = 0; n < 12; ++n) {
      const Index3 c(static_cast<int>(u(rng) * 10), static_cast<int>(u(rng) * 10),
                     static_cast<int>(u(rng) * 6));
      map.set(c.x(), c.y(), c.z(), Cell::kOccupied);
      blocked.push_back(c.cast<double>() * kRes);
    }
    const Vec3 p0(0.6 + 0.8 * u(rng), 0.6 + 0.8 * u(rng), 0.4 + 0.4 * u(rng));
    std::vector<MovingBox> boxes;
    for (int n = 0; n < 3; ++n) {
      const double az = 2 * M_PI * u(rng);
      const Vec3 dir(std::cos(az), std::sin(az), 0.0);
      const double speed = 0.5 + 2.5 * u(rng), T = 0.1 + 0.3 * u(rng);
      const Vec3 half(0.15 + 0.6 * u(rng), 0.15 + 0.6 * u(rng), 0.3 + 0.5 * u(rng));
      // Starts where its face + r is speed·T from p0, heading at it.
      boxes.push_back({p0 - dir * (speed * T + kRadius + half.x() * std::abs(dir.x()) +
                                   half.y() * std::abs(dir.y())),
                       dir * speed, half});
    }
    if (InContact(map, blocked, boxes, p0, 0.0)) continue;
    const ContactGeometry g = Geometry(map, boxes);
    const double tc = 0.25, t_end = tc + opt.horizon_s;
    const bool sure = CertifyUnavoidable(g, p0, 0.0, tc, opt);
    certified += sure;
    bool any = false;  // Some sampled trajectory escapes.
    for (const Vec3& d1 : dirs) {
      bool here = Escapes(map, blocked, boxes, p0, 0.0, t_end, d1 * kSpeed, t_end, Vec3::Zero());
      for (double s : {0.15, 0.3})  // Two-segment paths: a turn, or a stop, at s.
        for (const Vec3& d2 : {Vec3(-d1.y(), d1.x(), 0.0), Vec3(0, 0, 1), Vec3(Vec3::Zero())})
          here = here || Escapes(map, blocked, boxes, p0, 0.0, t_end, d1 * kSpeed, s, d2 * kSpeed);
      EXPECT_FALSE(sure && here) << "trial " << trial << ": escape along " << d1.transpose();
      any = any || here;
    }
    escaped_uncertified += !sure && any;
  }
  // Both sides occur, so the check above is not vacuous and the search can find escapes.
  EXPECT_GE(certified, 5) << "too few certified cases to test soundness";
  EXPECT_GE(escaped_uncertified, 5);
}

}  // namespace
}  // namespace dfsr::bench
