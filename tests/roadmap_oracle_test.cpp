// Oracle tests of the dynamic roadmap on small random maps: after every event the incremental
// graph equals the rebuilt one and passes the independent graph oracle, no leaf meets an
// inflated obstacle or a blocked voxel, and when every obstacle has left the roadmap and graph
// are the initial ones.
#include <gtest/gtest.h>

#include <cctype>

#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/graph_oracle.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

Obb RandomPose(Rng& rng, const Vec3& size) {
  const Vec3 c(rng.Uniform(0, size.x()), rng.Uniform(0, size.y()), rng.Uniform(0, size.z()));
  const Vec3 half(rng.Uniform(0.15, 0.6), rng.Uniform(0.15, 0.6), rng.Uniform(0.15, 1.0));
  return Obb::FromYaw(c, rng.Uniform(-3.14159, 3.14159), half);
}

// One combination of seams: graph updater, stabbing index, redundancy check.
struct Seams {
  std::string updater = "prior", stabbing = "brute", redundancy = "vertex";
  friend void PrintTo(const Seams& c, std::ostream* os) {
    *os << c.updater << " + " << c.stabbing << " + " << c.redundancy;
  }
};

class RoadmapOracle : public ::testing::TestWithParam<Seams> {};

TEST_P(RoadmapOracle, IncrementalEqualsRebuiltSafeAndRestores) {
  const Seams& c = GetParam();
  for (std::uint64_t seed : {1, 2}) {
    auto s = testing::BuildSmallRoadmap(seed, c.updater, "rils", c.stabbing, c.redundancy);
    DynamicRoadmap& rm = *s.roadmap;
    ASSERT_GT(rm.hierarchy().root_count(), 10U);
    for (const Piece& p : s.poly.polytopes)
      ASSERT_EQ(oracle::ExactStaticViolations(p, s.cspace), 0U);
    const NavigationGraph initial = rm.graph();
    ASSERT_GT(initial.edge_count(), 0U);
    Rng rng(seed * 77);
    std::vector<int> ids;
    for (int i = 0; i < 3; ++i) ids.push_back(rm.AddObstacle());
    std::vector<std::optional<Obb>> placed(ids.size());  // The poses as placed, not inflated.
    std::size_t decomposed = 0, restored = 0;
    oracle::GraphOracleMemo
        memo;  // As the scenario runner checks: answers of unchanged leaves reused.
    for (int event = 0; event < 60; ++event) {
      const int o = ids[static_cast<std::size_t>(event) % ids.size()];
      restored += rm.Restore(o);
      placed[static_cast<std::size_t>(o)] = RandomPose(rng, Vec3(8, 8, 3));
      decomposed += rm.Place(o, *placed[static_cast<std::size_t>(o)]);
      rm.UpdateGraph();
      const GraphDiff d = CompareWithRebuilt(rm);
      ASSERT_TRUE(d.empty()) << "event " << event << ": missing " << d.missing_edges << " extra "
                             << d.extra_edges << " doors " << d.door_mismatches << " vertices "
                             << d.missing_vertices << "/" << d.extra_vertices;
      oracle::GraphOracleOptions go;
      go.exact_sample = 64;  // Another 1/64 of the pairs exactly at each event.
      go.sample_salt = static_cast<std::uint64_t>(event);
      const oracle::GraphOracleReport g = oracle::CheckGraph(rm.hierarchy(), rm.graph(), go, &memo);
      ASSERT_TRUE(g.ok()) << "event " << event << ": " << g.Describe();
      ASSERT_EQ(oracle::ExactDynamicViolations(rm, placed, s.cspace.robot_radius), 0U)
          << "event " << event;
    }
    EXPECT_GT(decomposed, 20U);
    EXPECT_GT(restored, 10U);
    for (int o : ids) rm.Restore(o);
    rm.UpdateGraph();
    EXPECT_TRUE(IsRestoredTo(rm, initial));
  }
}

// Every registered updater with the reference index and check; then every registered index
// and check with `prior`. A variant is covered the moment it is registered.
std::vector<Seams> EveryVariant() {
  variants::RegisterBuiltinVariants();
  std::vector<Seams> out;
  for (const auto& u : variants::GraphUpdaters().names()) out.push_back({u, "brute", "vertex"});
  out.push_back({"prior(skip_opposite=false)", "brute", "vertex"});
  out.push_back({"prior(reuse_doors=false)", "brute", "vertex"});
  for (const auto& st : variants::StabbingIndexes().names())
    if (st != "brute") out.push_back({"prior", st, "vertex"});
  for (const auto& r : variants::RedundancyChecks().names())
    if (r != "vertex") out.push_back({"prior", "brute", r});
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryVariant, RoadmapOracle, ::testing::ValuesIn(EveryVariant()),
                         [](const auto& param_info) {
                           const Seams& c = param_info.param;
                           std::string n = c.updater + "_" + c.stabbing + "_" + c.redundancy;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace dfsr
