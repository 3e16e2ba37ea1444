// The HTML viewer in a real browser: headless Chromium (Debian's `chromium`) opens the files
// `dfsr render --out X.html` and `dfsr run --export-html` wrote, from file://, with
// SwiftShader's software WebGL, and takes screenshots; they must show the polytopes (the
// complete state's blue, blended with the white background by the viewer's transparency), and
// in a run the obstacles and pieces, not a blank page. Without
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

class Viewer : public testing::ScratchDir {
 protected:
  /// Skips (or fails under CI) without chromium; else the screenshot of `url` (800 x 600).
  open3d::geometry::Image Screenshot(const std::string& url) {
    open3d::geometry::Image image;
    const std::string chromium = Chromium();
    if (chromium.empty()) {
      if (std::getenv("CI") != nullptr)
        ADD_FAILURE() << "chromium is not installed (CI installs it)";
      return image;
    }
    const std::string shot = Path("shot.png");
    const std::string cmd = chromium +
                            " --headless --no-sandbox --disable-gpu-sandbox --use-gl=swiftshader "
                            "--enable-unsafe-swiftshader --hide-scrollbars --window-size=800,600 "
                            "--virtual-time-budget=15000 --screenshot=" +
                            shot + " '" + url + "' >" + Path("chromium.log") + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << testing::ReadFile(Path("chromium.log"));
    EXPECT_TRUE(open3d::io::ReadImage(shot, image)) << testing::ReadFile(Path("chromium.log"));
    EXPECT_EQ(image.width_, 800);
    EXPECT_EQ(image.height_, 600);
    return image;
  }
  /// Pixels `pick` accepts.
  template <class Pick>
  static std::size_t Count(const open3d::geometry::Image& image, Pick pick) {
    std::size_t n = 0;
    for (int y = 0; y < image.height_; ++y)
      for (int x = 0; x < image.width_; ++x) {
        const std::uint8_t* p = image.PointerAt<std::uint8_t>(x, y, 0);
        n += pick(p[0], p[1], p[2]) ? 1 : 0;
      }
    return n;
  }
};

TEST_F(Viewer, HeadlessChromiumScreenshotShowsThePolytopes) {
  if (Chromium().empty() && std::getenv("CI") == nullptr)
    GTEST_SKIP() << "chromium is not installed: apt-get install -y chromium to run this test";
  const testing::DfsrOutput o = testing::RunDfsr(
      "render --scenario cluster --coverage 0.5 --quiet --out " + Path("v.html"), dir_ / "run");
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  const open3d::geometry::Image image = Screenshot("file://" + Path("v.html"));
  ASSERT_FALSE(image.IsEmpty());
  // Bluish pixels: blue well above red, as the complete polytopes' #4285f4 over white is.
  const std::size_t bluish =
      Count(image, [](int r, int g, int b) { return b > r + 30 && b > g + 10; });
  RecordProperty("bluish", std::to_string(bluish));
  EXPECT_GT(bluish, 800U * 600U / 20);
}

TEST_F(Viewer, ARunsLastFrameShowsItsObstaclesAndPieces) {
  if (Chromium().empty() && std::getenv("CI") == nullptr)
    GTEST_SKIP() << "chromium is not installed: apt-get install -y chromium to run this test";
  const testing::DfsrOutput o = testing::RunDfsr(
      "run --scenario cluster --scale 0.5 --ticks 6 --export-every 5 --quiet --out " + Path("out") +
          " --export-html " + Path("html"),
      dir_ / "run");
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  const open3d::geometry::Image image =
      Screenshot("file://" + Path("html/cluster-default.html") + "#frame=1");
  ASSERT_FALSE(image.IsEmpty());
  // The obstacles' red (#ea4335, opaque, lit) and the pieces' green (#34a853, translucent).
  const std::size_t red =
      Count(image, [](int r, int g, int b) { return r > g + 80 && r > b + 80; });
  const std::size_t green =
      Count(image, [](int r, int g, int b) { return g > r + 20 && g > b + 20; });
  RecordProperty("red", std::to_string(red));
  RecordProperty("green", std::to_string(green));
  EXPECT_GT(red, 200U);
  EXPECT_GT(green, 200U);
}

TEST_F(Viewer, ARunsMapLayerShowsTheMapsVoxels) {
  if (Chromium().empty() && std::getenv("CI") == nullptr)
    GTEST_SKIP() << "chromium is not installed: apt-get install -y chromium to run this test";
  const testing::DfsrOutput o =
      testing::RunDfsr("run --scenario cluster --scale 0.5 --ticks 2 --quiet --out " + Path("out") +
                           " --export-html " + Path("html"),
                       dir_ / "run");
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  // The map layer is off until toggled; #show=map turns it on. Its lit grey (#969696) boxes:
  // grey pixels (no hue), neither the white background nor the black graph.
  const auto grey = [](int r, int g, int b) {
    return std::abs(r - g) < 8 && std::abs(g - b) < 8 && r > 60 && r < 225;
  };
  const std::string page = "file://" + Path("html/cluster-default.html");
  const std::size_t without = Count(Screenshot(page), grey);
  const std::size_t with = Count(Screenshot(page + "#show=map"), grey);
  RecordProperty("grey_without", std::to_string(without));
  RecordProperty("grey_with", std::to_string(with));
  EXPECT_GT(with, without + 800U * 600U / 50) << "the map layer shows no voxels";
}

}  // namespace
}  // namespace dfsr
