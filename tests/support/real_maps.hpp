// The real maps the tests read, named once: Debian's geb079.bt (liboctomap-dev's example data,
// an OctoMap corridor scan) and office1.pcd (a Kinect scan from PCL's test data, BSD-3, in the
// shared data folder beside the clone: DFSR_SHARED_DATA, which tests/CMakeLists.txt sets for
// the executables that read it). A test that needs one skips, saying why, when it is absent.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "dfsr/datasets/map_loader.hpp"

namespace dfsr::testing {

inline const std::string kGeb079 = "/usr/share/doc/liboctomap-dev/examples/data/geb079.bt";
#ifdef DFSR_SHARED_DATA
inline const std::filesystem::path kOffice1 =
    std::filesystem::path(DFSR_SHARED_DATA) / "office1.pcd";
#endif

/// office1.pcd as the tests read it: camera frame (y down, z forward), its points the obstacles
/// of an otherwise free box (a bare scan), a 0.15 m robot.
inline datasets::MapLoadOptions Office1LoadOptions() {
  datasets::MapLoadOptions o;
  o.up_axis = datasets::UpAxis::kMinusY;
  o.unknown_as = Cell::kFree;
  o.robot_radius = 0.15;
  return o;
}
/// The same as dfsr's command-line options.
inline const std::string kOffice1Flags = "--up-axis -y --unknown-as free --radius 0.15";

/// Empty if the real map at `path` is there, else why a test cannot run.
inline std::string MissingRealMap(const std::filesystem::path& path) {
  if (std::filesystem::exists(path)) return "";
  return path.string() + (path == kGeb079 ? " not installed (Debian's liboctomap-dev)"
                                          : " is absent (the shared data folder sits beside "
                                            "the clone)");
}

}  // namespace dfsr::testing

/// Skips the test, saying why, unless the real map at `path` is there.
#define DFSR_SKIP_WITHOUT(path)                                               \
  if (const std::string dfsr_missing = ::dfsr::testing::MissingRealMap(path); \
      !dfsr_missing.empty())                                                  \
  GTEST_SKIP() << dfsr_missing
