// The obstacle-track CSV (docs/FORMATS.md): tracks in the map's frame, interpolation between
// timed poses, presence only within a track's time span, and every malformed file refused
// with its name and line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dfsr/datasets/obstacle_csv.hpp"
#include "support/expect_error.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr::datasets {
namespace {

using testing::ThrowsErrorWith;

class ObstacleCsv : public testing::ScratchDir {};

TEST_F(ObstacleCsv, TracksInterpolateAndFollowTheMapFrame) {
  // Columns in any order, comments, blank lines, CRLF endings, ids that are names; the rows
  // of two obstacles interleaved.
  const std::string path =
      Write("walk.csv",
            "# a tracker's output\r\n"
            "id, t, x, y, z, hx, hy, hz, qw, qx, qy, qz\r\n"
            "\r\n"
            "bob, 1.0, 0, 0, 1, 0.2, 0.3, 0.9, 1, 0, 0, 0\r\n"
            "eve, 0.0, 5, 5, 1, 0.2, 0.2, 0.5, 1, 0, 0, 0\r\n"
            "bob, 2.0, 2, 0, 1, 0.4, 0.3, 0.9, 0.70710678, 0, 0, 0.70710678\r\n"
            "eve, 4.0, 5, 1, 1, 0.2, 0.2, 0.5, 1, 0, 0, 0\r\n");
  const std::vector<DynamicObstacle> obs = ReadObstacleCsv(path);
  ASSERT_EQ(obs.size(), 2U);  // in the order of their first rows
  const DynamicObstacle& bob = obs[0];
  EXPECT_EQ(bob.kind, "track");
  ASSERT_EQ(bob.track.size(), 2U);
  EXPECT_FALSE(bob.PlacedAt(0.5).has_value()) << "not in the scene before its first row";
  EXPECT_FALSE(bob.PlacedAt(2.01).has_value()) << "nor after its last";
  const Obb mid = *bob.PlacedAt(1.5);
  EXPECT_TRUE(mid.center.isApprox(Vec3(1, 0, 1), 1e-12));
  EXPECT_NEAR(mid.half.x(), 0.3, 1e-12);
  // Halfway from yaw 0 to yaw 90 degrees: yaw 45 degrees (normalised lerp is exact there).
  EXPECT_NEAR(mid.rotation(0, 0), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(mid.rotation(1, 0), std::sqrt(0.5), 1e-9);
  EXPECT_NO_THROW(mid.Validate());
  EXPECT_TRUE(bob.PlacedAt(2.0)->center.isApprox(Vec3(2, 0, 1)));
  EXPECT_TRUE(obs[1].PlacedAt(2.0)->center.isApprox(Vec3(5, 3, 1)));

  // A camera-frame map (up axis -y) shifted into its local frame: the CSV is in the map
  // file's coordinates, so its poses go through the same rotation and shift.
  ObstacleCsvOptions o;
  o.rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // UpAxisRotation(kMinusY): file -y is up
  o.shift = Vec3(10, 20, 30);
  const std::vector<DynamicObstacle> moved = ReadObstacleCsv(path, o);
  const Obb start = *moved[0].PlacedAt(1.0);
  EXPECT_TRUE(start.center.isApprox(o.rotation * Vec3(0, 0, 1) - o.shift));
  EXPECT_TRUE(start.rotation.isApprox(o.rotation, 1e-12));
}

TEST_F(ObstacleCsv, HalfExtentsAndOrientationAreOptionalColumns) {
  const std::string path = Write("bare.csv", "t,id,x,y,z\n0,1,0,0,0\n1,1,1,0,0\n");
  EXPECT_TRUE(ThrowsErrorWith([&] { ReadObstacleCsv(path); }, "no half-extent columns"));
  ObstacleCsvOptions o;
  o.default_half = Vec3(0.25, 0.25, 0.9);
  const std::vector<DynamicObstacle> obs = ReadObstacleCsv(path, o);
  ASSERT_EQ(obs.size(), 1U);
  EXPECT_EQ(obs[0].PlacedAt(0.5)->half, Vec3(0.25, 0.25, 0.9));
  EXPECT_TRUE(obs[0].PlacedAt(0.5)->rotation.isIdentity());
}

struct BadCsv {
  const char* name;
  const char* text;
  const char* problem;  ///< Part of the message after the file name.
};

class BadObstacleCsv : public testing::ScratchDir, public ::testing::WithParamInterface<BadCsv> {};

TEST_P(BadObstacleCsv, IsRefusedNamingFileAndLine) {
  const std::string path = Write("bad.csv", GetParam().text);
  EXPECT_TRUE(ThrowsErrorWith([&] { ReadObstacleCsv(path); }, "obstacle CSV '" + path + "'"));
  EXPECT_TRUE(ThrowsErrorWith([&] { ReadObstacleCsv(path); }, GetParam().problem));
}

constexpr const char* kHead = "t,id,x,y,z,qw,qx,qy,qz,hx,hy,hz\n";

INSTANTIATE_TEST_SUITE_P(
    Errors, BadObstacleCsv,
    ::testing::Values(
        BadCsv{"empty", "", "no header line"},
        BadCsv{"comments_only", "# nothing\n\n", "no header line"},
        BadCsv{"header_only", kHead, "no rows after the header"},
        BadCsv{"unknown_column", "t,id,x,y,z,colour\n",
               "line 1: unknown column 'colour'; known: t,id"},
        BadCsv{"repeated_column", "t,id,x,y,z,x\n", "line 1: column 'x' appears twice"},
        BadCsv{"missing_column", "t,id,x,y\n", "line 1: no column 'z' (required: t,id,x,y,z"},
        BadCsv{"partial_quaternion", "t,id,x,y,z,qw,qx,qy\n",
               "columns qw,qx,qy,qz come together; missing qz"},
        BadCsv{"truncated_line", "t,id,x,y,z,hx,hy,hz\n0,a,0,0,0,1,1,1\n1,a,1,0,0,1,1\n",
               "line 3: 7 fields, the header has 8 (a truncated line?)"},
        BadCsv{"extra_field", "t,id,x,y,z,hx,hy,hz\n0,a,0,0,0,1,1,1,9\n",
               "line 2: 9 fields, the header has 8"},
        BadCsv{"nan", "t,id,x,y,z,hx,hy,hz\n0,a,nan,0,0,1,1,1\n",
               "line 2: column 'x': 'nan' is not a finite number"},
        BadCsv{"infinite", "t,id,x,y,z,hx,hy,hz\n0,a,0,0,inf,1,1,1\n",
               "line 2: column 'z': 'inf' is not a finite number"},
        BadCsv{"not_a_number", "t,id,x,y,z,hx,hy,hz\n0,a,0,1.5m,0,1,1,1\n",
               "line 2: column 'y': '1.5m' is not a number"},
        BadCsv{"empty_field", "t,id,x,y,z,hx,hy,hz\n0,a,0,,0,1,1,1\n",
               "line 2: column 'y' is empty"},
        BadCsv{"empty_id", "t,id,x,y,z,hx,hy,hz\n0,,0,0,0,1,1,1\n", "line 2: column 'id' is empty"},
        BadCsv{"negative_time", "t,id,x,y,z,hx,hy,hz\n-1,a,0,0,0,1,1,1\n",
               "line 2: time -1 s is negative"},
        BadCsv{"zero_half", "t,id,x,y,z,hx,hy,hz\n0,a,0,0,0,1,0,1\n",
               "line 2: half-extents hx,hy,hz must be > 0"},
        BadCsv{"bad_quaternion", "t,id,x,y,z,qw,qx,qy,qz,hx,hy,hz\n0,a,0,0,0,1,1,0,0,1,1,1\n",
               "line 2: quaternion (qw,qx,qy,qz) has norm 1.41421; a unit quaternion is needed"},
        BadCsv{"zero_quaternion", "t,id,x,y,z,qw,qx,qy,qz,hx,hy,hz\n0,a,0,0,0,0,0,0,0,1,1,1\n",
               "line 2: quaternion (qw,qx,qy,qz) has norm 0"},
        BadCsv{"unsorted_times",
               "t,id,x,y,z,hx,hy,hz\n0,a,0,0,0,1,1,1\n2,a,1,0,0,1,1,1\n0,b,0,0,0,1,1,1\n"
               "1,a,2,0,0,1,1,1\n",
               "line 5: time 1 s of obstacle 'a' is not after its previous row's 2 s (line 3)"},
        BadCsv{"repeated_time", "t,id,x,y,z,hx,hy,hz\n0,a,0,0,0,1,1,1\n0,a,1,0,0,1,1,1\n",
               "line 3: time 0 s of obstacle 'a' is not after"},
        BadCsv{"single_row",
               "t,id,x,y,z,hx,hy,hz\n0,a,0,0,0,1,1,1\n0,b,0,0,0,1,1,1\n1,a,1,0,0,1,1,1\n",
               "line 3: obstacle 'b' has a single row"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_F(ObstacleCsv, MissingFileIsNamed) {
  EXPECT_TRUE(ThrowsErrorWith([&] { ReadObstacleCsv(Path("absent.csv")); },
                              "obstacle CSV '" + Path("absent.csv") + "': cannot open the file"));
}

}  // namespace
}  // namespace dfsr::datasets
