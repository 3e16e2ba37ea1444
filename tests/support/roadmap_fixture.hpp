// Small maps and roadmaps for tests: built in milliseconds, deterministic from a seed.
#pragma once

#include <memory>

#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/polyhedronization.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::testing {

/// A map of size (x, y, z) m at 0.2 m with `blocks` random boxes (1-4 voxels a side, full
/// height pillars every third), plus the c-space for robot radius 0.2 m.
inline OccupancyGrid RandomBlockMap(std::uint64_t seed, const Vec3& size = Vec3(8, 8, 3),
                                    int blocks = 25) {
  const double res = 0.2;
  const Index3 dims((size / res).array().round().cast<int>());
  OccupancyGrid g(dims, Vec3::Zero(), res);
  Rng rng(seed);
  for (int b = 0; b < blocks; ++b) {
    const Vec3 c(rng.Uniform(0, size.x()), rng.Uniform(0, size.y()), rng.Uniform(0, size.z()));
    Vec3 half(rng.Uniform(0.1, 0.5), rng.Uniform(0.1, 0.5), rng.Uniform(0.1, 0.8));
    Aabb box = Aabb::Centered(c, half);
    if (b % 3 == 0) {
      box.lo.z() = 0;
      box.hi.z() = size.z();
    }
    g.FillBox(box, Cell::kOccupied);
  }
  return g;
}

struct SmallRoadmap {
  CspaceMap cspace;
  PolyhedronizationResult poly;
  std::unique_ptr<DynamicRoadmap> roadmap;
};

inline SmallRoadmap BuildSmallRoadmap(std::uint64_t seed, const std::string& updater = "prior",
                                      const std::string& generator = "rils",
                                      const std::string& stabbing = "brute",
                                      const std::string& redundancy = "vertex") {
  variants::RegisterBuiltinVariants();
  SmallRoadmap s;
  s.cspace = CspaceMap::Build(RandomBlockMap(seed), 0.2);
  PolyhedronizationOptions o;
  o.seed = seed;
  o.target_coverage = 0.85;
  o.box_half = Vec3(1.5, 1.5, 1.5);
  auto gen = variants::SeedGenerators().Create(generator);
  s.poly = Polyhedronize(s.cspace, *gen, o);
  std::vector<Piece> roots = s.poly.polytopes;
  s.roadmap = std::make_unique<DynamicRoadmap>(
      std::move(roots), variants::StabbingIndexes().Create(stabbing),
      variants::RedundancyChecks().Create(redundancy), variants::GraphUpdaters().Create(updater));
  s.roadmap->BuildGraph();
  return s;
}

}  // namespace dfsr::testing
