// The HTML viewer in a real browser: headless Chromium (Debian's `chromium`) opens the file
// `dfsr render --out X.html` wrote, from file://, with SwiftShader's software WebGL, and takes
// a screenshot; the screenshot must show the polytopes (the complete state's blue, blended
// with the white background by the viewer's transparency), not a blank page. Without
// chromium the test skips, saying so, on a developer machine; under CI (the CI variable set)
// it fails, since CI installs chromium (scripts/packages.txt).
#include <gtest/gtest.h>
#include <open3d/io/ImageIO.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/run_dfsr.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr {
namespace {

namespace fs = std::filesystem;

std::string Chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(p)) return p;
  return "";
}

class Viewer : public testing::ScratchDir {};

TEST_F(Viewer, HeadlessChromiumScreenshotShowsThePolytopes) {
  const std::string chromium = Chromium();
  if (chromium.empty()) {
    if (std::getenv("CI") != nullptr) FAIL() << "chromium is not installed (CI installs it)";
    GTEST_SKIP() << "chromium is not installed: apt-get install -y chromium to run this test";
  }
  const testing::DfsrOutput o = testing::RunDfsr(
      "render --scenario cluster --coverage 0.5 --quiet --out " + Path("v.html"), dir_ / "run");
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  const std::string shot = Path("shot.png");
  const std::string cmd = chromium +
                          " --headless --no-sandbox --disable-gpu-sandbox --use-gl=swiftshader "
                          "--enable-unsafe-swiftshader --hide-scrollbars --window-size=800,600 "
                          "--virtual-time-budget=15000 --screenshot=" +
                          shot + " file://" + Path("v.html") + " >" + Path("chromium.log") +
                          " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << testing::ReadFile(Path("chromium.log"));
  open3d::geometry::Image image;
  ASSERT_TRUE(open3d::io::ReadImage(shot, image)) << testing::ReadFile(Path("chromium.log"));
  ASSERT_EQ(image.width_, 800);
  ASSERT_EQ(image.height_, 600);
  // Bluish pixels: blue well above red, as the complete polytopes' #4285f4 over white is.
  std::size_t bluish = 0, drawn = 0;
  for (int y = 0; y < image.height_; ++y)
    for (int x = 0; x < image.width_; ++x) {
      const std::uint8_t* p = image.PointerAt<std::uint8_t>(x, y, 0);
      bluish += (p[2] > p[0] + 30 && p[2] > p[1] + 10) ? 1 : 0;
      drawn += (p[0] < 250 || p[1] < 250 || p[2] < 250) ? 1 : 0;
    }
  RecordProperty("bluish", std::to_string(bluish));
  EXPECT_GT(bluish, 800U * 600U / 20) << "drawn " << drawn;
}

}  // namespace
}  // namespace dfsr
