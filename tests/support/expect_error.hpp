// What a test asks of a failure: a dfsr::Error whose message names the problem.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <string_view>

#include "dfsr/geometry/types.hpp"

namespace dfsr::testing {

/// The message of the dfsr::Error that `f` throws, or "(no dfsr::Error thrown)".
inline std::string ErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no dfsr::Error thrown)";
}

/// Success if `f` throws a dfsr::Error whose message contains `part`; the failure says what
/// was thrown instead. Use as EXPECT_TRUE(ThrowsErrorWith([&] { ... }, "part")).
inline ::testing::AssertionResult ThrowsErrorWith(const std::function<void()>& f,
                                                  std::string_view part) {
  try {
    f();
  } catch (const Error& e) {
    if (std::string_view(e.what()).find(part) != std::string_view::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "the dfsr::Error does not contain '" << part << "': " << e.what();
  }
  return ::testing::AssertionFailure()
         << "no dfsr::Error thrown (expected one containing '" << part << "')";
}

}  // namespace dfsr::testing
