// Polyhedronization (Algorithm 1) on worker threads: the batch fixes the result, so 1 to 4
// threads (4: more than CI's two cores, so workers interleave) give the same polytopes and counts
// for every registered seed generator.
#include <gtest/gtest.h>

#include "dfsr/roadmap/polyhedronization.hpp"
#include "dfsr/variants/registry.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

void ExpectSameForAnyThreadCount(const CspaceMap& map, PolyhedronizationOptions o,
                                 const std::string& context) {
  for (const std::string& name : variants::SeedGenerators().names()) {
    SCOPED_TRACE(context + ", generator " + name);
    const auto gen = variants::SeedGenerators().Create(name);
    o.threads = 1;
    const PolyhedronizationResult serial = Polyhedronize(map, *gen, o);
    EXPECT_GE(serial.coverage, o.target_coverage);
    EXPECT_EQ(serial.samples, serial.polytopes.size() + serial.rejected);
    EXPECT_EQ(serial.polytope_seconds.size(), serial.samples);
    for (int threads : {2, 3, 4}) {
      SCOPED_TRACE("threads " + std::to_string(threads));
      o.threads = threads;
      std::size_t progress_calls = 0;
      o.progress = [&](std::size_t n, double) { EXPECT_EQ(n, ++progress_calls); };
      const PolyhedronizationResult par = Polyhedronize(map, *gen, o);
      o.progress = nullptr;
      EXPECT_EQ(progress_calls, par.polytopes.size());
      EXPECT_EQ(par.samples, serial.samples);
      EXPECT_EQ(par.rejected, serial.rejected);
      EXPECT_EQ(par.free_voxels, serial.free_voxels);
      EXPECT_EQ(par.coverage, serial.coverage);
      EXPECT_EQ(par.polytope_seconds.size(), serial.polytope_seconds.size());
      ASSERT_EQ(par.polytopes.size(), serial.polytopes.size());
      for (std::size_t i = 0; i < par.polytopes.size(); ++i)
        ASSERT_TRUE(par.polytopes[i].poly == serial.polytopes[i].poly) << "polytope " << i;
    }
  }
}

TEST(Polyhedronization, ClusterIsTheSameOnAnyThreadCount) {
  variants::RegisterBuiltinVariants();
  const CspaceMap cs = testing::CspaceOf(testing::ReducedCluster());
  PolyhedronizationOptions o;
  o.seed = 7;
  ExpectSameForAnyThreadCount(cs, o, "cluster 0.3");
}

TEST(Polyhedronization, RandomBlocksAreTheSameOnAnyThreadCount) {
  variants::RegisterBuiltinVariants();
  const CspaceMap cs = CspaceMap::Build(testing::RandomBlockMap(3), 0.2);
  PolyhedronizationOptions o;
  o.seed = 3;
  o.target_coverage = 0.85;
  o.box_half = Vec3(1.5, 1.5, 1.5);
  o.batch = 5;  // Not a multiple of the thread counts: rounds split unevenly over workers.
  ExpectSameForAnyThreadCount(cs, o, "random blocks");
}

TEST(Polyhedronization, RejectsBadThreadsAndBatch) {
  variants::RegisterBuiltinVariants();
  const CspaceMap cs = CspaceMap::Build(testing::RandomBlockMap(3), 0.2);
  const auto gen = variants::SeedGenerators().Create("rils");
  PolyhedronizationOptions o;
  o.threads = -1;
  EXPECT_THROW(Polyhedronize(cs, *gen, o), Error);
  o.threads = 2;
  o.batch = 0;
  EXPECT_THROW(Polyhedronize(cs, *gen, o), Error);
}

}  // namespace
}  // namespace dfsr
