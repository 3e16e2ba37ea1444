// The seed-generator comparison on a reduced cluster map: one row per registered generator,
// the same seeds for all, the generator contract (seed contained, exact static safety after
// repair) on every seed, and a JSON document that parses back with the documented keys.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dfsr/bench/seed_comparison.hpp"
#include "dfsr/variants/registry.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

TEST(SeedComparison, SameSeedsContractAndJsonOnReducedCluster) {
  variants::RegisterBuiltinVariants();
  const datasets::Scenario sc = testing::ReducedCluster();
  bench::SeedComparisonOptions o;
  o.seeds = 40;
  const bench::SeedComparisonResult r = bench::CompareSeedGenerators(sc, o);

  const std::vector<std::string> names = variants::SeedGenerators().names();
  ASSERT_EQ(r.generators.size(), names.size());
  ASSERT_EQ(r.seeds.size(), 40U);
  for (const auto& g : r.generators) {
    SCOPED_TRACE(g.spec);
    ASSERT_EQ(g.samples.size(), r.seeds.size());
    for (std::size_t i = 0; i < r.seeds.size(); ++i) EXPECT_EQ(g.samples[i].seed, r.seeds[i]);
    EXPECT_EQ(g.seeds_with_violations, 0U) << "repaired output meets a blocked voxel";
    EXPECT_DOUBLE_EQ(g.contained_fraction, 1.0);
    EXPECT_GT(g.median_volume, 0.0);
    EXPECT_GT(g.polytopes, 0U);
    // Whole map once per thread count, and the same roadmap for each.
    ASSERT_EQ(g.whole_map.size(), o.polyhedronize_threads.size());
    EXPECT_TRUE(g.whole_map_identical);
    for (const auto& w : g.whole_map) {
      EXPECT_EQ(w.polytopes, g.polytopes);
      EXPECT_DOUBLE_EQ(w.coverage, g.coverage);
      EXPECT_GT(w.seconds, 0.0);
    }
    if (g.has_repair) {
      // Voxel-centre points leave cubes cut by the planes: the repair must have had work to do.
      EXPECT_GT(g.seeds_with_violations_before_repair, 0U) << g.spec;
    }
    if (g.spec.rfind("rils", 0) == 0) {
      EXPECT_DOUBLE_EQ(g.volume_ge_rils_fraction, 1.0);
    }
  }

  const auto doc = nlohmann::json::parse(bench::SeedComparisonJson(r));
  for (const char* key :
       {"scenario", "free_voxels", "box_half", "rng_seed", "seeds", "context", "generators"})
    EXPECT_TRUE(doc.contains(key)) << key;
  EXPECT_EQ(doc["scenario"], "cluster");
  EXPECT_TRUE(doc["context"].contains("commit"));
  ASSERT_EQ(doc["generators"].size(), names.size());
  for (const auto& g : doc["generators"]) {
    for (const char* key : {"spec", "has_repair", "summary", "polyhedronization", "samples"})
      EXPECT_TRUE(g.contains(key)) << key;
    for (const char* key : {"median_ms", "p95_ms", "median_faces", "median_volume",
                            "contained_fraction", "seeds_with_violations",
                            "seeds_with_violations_before_repair", "volume_ge_rils_fraction"})
      EXPECT_TRUE(g["summary"].contains(key)) << key;
    EXPECT_EQ(g["samples"]["ms"].size(), 40U);
    for (const char* key :
         {"polytopes", "coverage", "samples", "seconds", "identical_across_threads", "runs"})
      EXPECT_TRUE(g["polyhedronization"].contains(key)) << key;
    ASSERT_EQ(g["polyhedronization"]["runs"].size(), 2U);
    EXPECT_EQ(g["polyhedronization"]["runs"][1]["threads"], 2);
  }
  const std::string md = bench::SeedComparisonMarkdown(r);
  EXPECT_NE(md.find("| generator |"), std::string::npos);
  EXPECT_NE(md.find("Whole-map polyhedronization"), std::string::npos);
  EXPECT_NE(md.find("2 threads (s)"), std::string::npos);
}

TEST(SeedComparison, UnknownGeneratorIsAClearErrorBeforeAnyWork) {
  variants::RegisterBuiltinVariants();
  const datasets::Scenario sc = testing::ReducedCluster(0.2);
  bench::SeedComparisonOptions o;
  o.generators = {"rils", "no_such_generator"};
  EXPECT_THROW(bench::CompareSeedGenerators(sc, o), Error);
}

}  // namespace
}  // namespace dfsr
