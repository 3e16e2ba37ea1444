// The shared test helpers (tests/support) can fail: a check that cannot fail tests nothing.
#include <gtest/gtest.h>

#include "support/expect_error.hpp"
#include "support/text.hpp"

namespace dfsr {
namespace {

TEST(ThrowsErrorWith, NeedsADfsrErrorContainingThePart) {
  EXPECT_TRUE(testing::ThrowsErrorWith([] { throw Error("bad spec 'x'"); }, "spec"));
  EXPECT_FALSE(testing::ThrowsErrorWith([] {}, "spec"));  // Nothing thrown.
  EXPECT_FALSE(testing::ThrowsErrorWith([] { throw Error("bad spec"); }, "seed"));
  EXPECT_FALSE(testing::ThrowsErrorWith([] {}, ""));  // Even the empty part needs an error.
}

TEST(ErrorMessage, IsTheMessageOrSaysNothingWasThrown) {
  EXPECT_EQ(testing::ErrorMessage([] { throw Error("disk on fire"); }), "disk on fire");
  EXPECT_EQ(testing::ErrorMessage([] {}), "(no dfsr::Error thrown)");
}

TEST(Text, ContainsAndReadFile) {
  EXPECT_TRUE(testing::Contains("median [IQR] CV", "[IQR]"));
  EXPECT_FALSE(testing::Contains("median", "p95"));
  EXPECT_EQ(testing::ReadFile("/nonexistent/dfsr.txt"), "");
  EXPECT_TRUE(
      testing::Contains(testing::ReadFile(DFSR_TEST_FIXTURES "/bad_matrix.json"), "colour"));
}

}  // namespace
}  // namespace dfsr
