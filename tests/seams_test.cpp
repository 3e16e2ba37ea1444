// The one seam table (variants/seams.hpp) and SeamSpecs, the value of a variant combination.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dfsr/geometry/types.hpp"
#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::variants {
namespace {

// The order is the matrix expansion order (cell indexes depend on it) and the record names are
// those of results.jsonl: both are fixed.
TEST(SeamTable, CanonicalOrderAndNames) {
  std::string keys, records;
  for (const SeamInfo& info : Seams()) {
    keys += std::string(keys.empty() ? "" : ",") + info.key;
    records += std::string(records.empty() ? "" : ",") + info.record;
  }
  EXPECT_EQ(keys, "seed_generator,redundancy,stabbing,graph_update,query,door");
  EXPECT_EQ(records, "seed,redundancy,stabbing,graph_update,query,door");
  EXPECT_EQ(Seams().size(), kSeamCount);
}

TEST(SeamTable, KeysFlagsRecordsAndTitlesAreUniqueAndComplete) {
  std::set<std::string> keys, flags, records, titles;
  for (std::size_t i = 0; i < Seams().size(); ++i) {
    const SeamInfo& info = Seams()[i];
    EXPECT_EQ(static_cast<std::size_t>(info.seam), i) << "row " << i << " is not its seam";
    EXPECT_EQ(&InfoOf(info.seam), &info);
    EXPECT_TRUE(keys.insert(info.key).second) << info.key;
    EXPECT_TRUE(flags.insert(info.flag).second) << info.flag;
    EXPECT_TRUE(records.insert(info.record).second) << info.record;
    EXPECT_TRUE(titles.insert(info.title).second) << info.title;
    EXPECT_GT(std::string(info.help).size(), 10U) << info.key;
    EXPECT_EQ(std::string(info.flag).find('_'), std::string::npos) << "flags use dashes";
    EXPECT_EQ(SeamFromKey(info.key), info.seam);
    EXPECT_EQ(SeamFromRecord(info.record), info.seam);
    EXPECT_FALSE(VariantNames(info.seam).empty()) << info.key << " has no registry entries";
  }
}

TEST(SeamTable, UnknownNamesListTheValidOnes) {
  try {
    SeamFromKey("seed");  // A record name, not a key.
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seed_generator, redundancy"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SeamFromRecord("seed_generator"), Error);
  try {
    CanonicalSpec(Seam::kDoor, "nope");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("chebyshev"), std::string::npos) << e.what();
  }
}

TEST(SeamSpecs, StoresCanonicalSpecsAndRecordMaps) {
  SeamSpecs s;
  EXPECT_FALSE(s.complete());
  EXPECT_TRUE(s.ToRecordMap().empty());
  s.Set(Seam::kSeedGenerator, "rils").Set(Seam::kStabbing, "segment_tree( leaf = 4 )");
  EXPECT_EQ(s[Seam::kSeedGenerator], "rils(points=centres,repair=true)");
  EXPECT_EQ(s[Seam::kStabbing], "segment_tree(leaf=4)");
  EXPECT_EQ(s[Seam::kDoor], "");
  EXPECT_EQ(s.ToRecordMap(),
            (std::map<std::string, std::string>{{"seed", "rils(points=centres,repair=true)"},
                                                {"stabbing", "segment_tree(leaf=4)"}}));
  for (const SeamInfo& info : Seams())
    if (s[info.seam].empty()) s.Set(info.seam, VariantNames(info.seam).front());
  EXPECT_TRUE(s.complete());
  EXPECT_EQ(s.ToRecordMap().size(), kSeamCount);
  SeamSpecs t = s;
  EXPECT_EQ(s, t);
  t.Set(Seam::kStabbing, "segment_tree(leaf=5)");
  EXPECT_NE(s, t);
  // A bad spec throws and leaves the value as it was.
  EXPECT_THROW(t.Set(Seam::kStabbing, "segment_tree(leaf=0)"), Error);
  EXPECT_EQ(t[Seam::kStabbing], "segment_tree(leaf=5)");
}

}  // namespace
}  // namespace dfsr::variants
