// Small maps and roadmaps for tests, deterministic from a seed: random block maps (built in
// milliseconds) and the reduced cluster scenario (a fraction of a second).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dfsr/datasets/scenario.hpp"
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

/// A roadmap built for a test, with the c-space and the polyhedronization it came from (the
/// roots are kept in `poly` as well as in the roadmap).
struct SmallRoadmap {
  CspaceMap cspace;
  PolyhedronizationResult poly;
  std::unique_ptr<DynamicRoadmap> roadmap;
};

/// Covers `cspace` with `generator`'s polytopes (options `po`) and builds the roadmap of the
/// named seams on them, with its graph.
inline SmallRoadmap BuildRoadmap(CspaceMap cspace, const PolyhedronizationOptions& po,
                                 const std::string& updater, const std::string& generator,
                                 const std::string& stabbing, const std::string& redundancy,
                                 const RoadmapOptions& ro = {}) {
  variants::RegisterBuiltinVariants();
  SmallRoadmap s;
  s.cspace = std::move(cspace);
  auto gen = variants::SeedGenerators().Create(generator);
  s.poly = Polyhedronize(s.cspace, *gen, po);
  std::vector<Piece> roots = s.poly.polytopes;
  s.roadmap = std::make_unique<DynamicRoadmap>(std::move(roots),
                                               variants::StabbingIndexes().Create(stabbing),
                                               variants::RedundancyChecks().Create(redundancy),
                                               variants::GraphUpdaters().Create(updater), ro);
  s.roadmap->BuildGraph();
  return s;
}

/// The roadmap of RandomBlockMap(seed), covered to 85 % with +-1.5 m boxes.
inline SmallRoadmap BuildSmallRoadmap(std::uint64_t seed, const std::string& updater = "prior",
                                      const std::string& generator = "rils",
                                      const std::string& stabbing = "brute",
                                      const std::string& redundancy = "vertex") {
  PolyhedronizationOptions o;
  o.seed = seed;
  o.target_coverage = 0.85;
  o.box_half = Vec3(1.5, 1.5, 1.5);
  return BuildRoadmap(CspaceMap::Build(RandomBlockMap(seed), 0.2), o, updater, generator, stabbing,
                      redundancy);
}

/// The cluster scenario (seed 1) at `scale`: the tests' reduced real-style map. Scale 0.3 is
/// a 15 x 15 m map that polyhedronizes in a fraction of a second.
inline datasets::Scenario ReducedCluster(double scale = 0.3) {
  datasets::ScenarioOptions so;
  so.scale = scale;
  return datasets::MakeScenario("cluster", 1, so);
}

/// The c-space of a scenario for its own robot.
inline CspaceMap CspaceOf(const datasets::Scenario& sc) {
  return CspaceMap::Build(sc.map, sc.robot_radius);
}

/// The roadmap of a cluster scenario such as ReducedCluster(): rils roots from
/// polyhedronization seed 7 (default options), brute, vertex and prior, roadmap options `ro`.
inline SmallRoadmap BuildClusterRoadmap(const datasets::Scenario& sc,
                                        const RoadmapOptions& ro = {}) {
  PolyhedronizationOptions po;
  po.seed = 7;
  return BuildRoadmap(CspaceOf(sc), po, "prior", "rils", "brute", "vertex", ro);
}

}  // namespace dfsr::testing
