#include "dfsr/variants/rils.hpp"

#include <algorithm>
#include <numeric>

namespace dfsr::variants {

std::string Rils::spec() const {
  std::string s = "rils(points=";
  s += ToString(options_.points);
  s += options_.repair ? ",repair=true)" : ",repair=false)";
  return s;
}

std::optional<Polytope> Rils::DoGenerate(const SeedRequest& req, const CspaceMap& map,
                                         Rng& rng) const {
  constexpr double kOnPlane = 1e-10;  // m: DecompUtil's inside-test tolerance.
  std::vector<Vec3> points;
  map.ObstaclePointsIn(req.box, options_.points, points);
  // Nearest first (ties by index: deterministic).
  std::vector<double> dist2(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) dist2[i] = (points[i] - req.seed).squaredNorm();
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0U);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return dist2[a] != dist2[b] ? dist2[a] < dist2[b] : a < b;
  });
  std::vector<std::uint8_t> alive(points.size(), 1);
  Polytope poly;
  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    const std::uint32_t i = order[oi];
    if (!alive[i]) continue;
    const Vec3 dir = points[i] - req.seed;
    const double len = dir.norm();
    if (len < 1e-12) return std::nullopt;  // The seed is an obstacle point.
    const Halfspace plane{dir / len, dir.dot(points[i]) / len};
    poly.AddUnitRow(plane);
    for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
      const std::uint32_t j = order[oj];
      if (alive[j] && plane.SignedDistance(points[j]) >= -kOnPlane) alive[j] = 0;
    }
  }
  const Polytope box = Polytope::FromAabb(req.box);
  for (const Halfspace& r : box.rows()) poly.AddUnitRow(r);
  if (options_.repair) RepairStaticSafety(poly, req.seed, req.box, map, rng);
  return poly;
}

}  // namespace dfsr::variants
