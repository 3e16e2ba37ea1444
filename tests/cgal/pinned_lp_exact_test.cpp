// The ill-conditioned door LPs tests/lp_test.cpp pins: their pinned radii are CGAL's exact
// Chebyshev radii (rounded to double), not a double solver's answer.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/pinned_door_lps.hpp"
#include "dfsr/variants/exact_safety.hpp"

namespace dfsr {
namespace {

void ExpectPinnedIsExact(const std::vector<testing::PinnedDoorLp>& cases) {
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const double exact = oracle::ExactChebyshevRadius(cases[i].rows, {}, 1e3);
    EXPECT_NEAR(cases[i].radius, exact, 1e-15)
        << "case " << i << ": exact radius " << std::hexfloat << exact;
    std::printf("case %zu: pinned %.17g exact %.17g\n", i, cases[i].radius, exact);
  }
}

TEST(PinnedDoorLps, DependentWorkingSetRadiiAreExact) {
  ExpectPinnedIsExact(testing::DependentWorkingSetDoorLps());
}

TEST(PinnedDoorLps, ThinWedgeRadiiAreExact) { ExpectPinnedIsExact(testing::ThinWedgeDoorLps()); }

TEST(PinnedDoorLps, DriftedWorkingSetRadiiAreExact) {
  ExpectPinnedIsExact(testing::DriftedWorkingSetDoorLps());
}

}  // namespace
}  // namespace dfsr
