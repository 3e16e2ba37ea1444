// Hostile scenes: inputs at the edges of what the roadmap accepts, each with a defined outcome.
// Either a clear refusal (dfsr::Error naming the problem) or a correct result, checked after
// every event by the oracles: the exact safety oracle (CGAL, recomputing the inflated boxes from
// the poses given here), the graph rebuilt from scratch, and the initial roadmap once every
// obstacle has left. No scene may crash, hang or leave an unsafe leaf.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "dfsr/datasets/map_loader.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "dfsr/geometry/kernel_range.hpp"
#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr {
namespace {

// A dfsr::Error whose message names the problem (support/expect_error.hpp).
#define EXPECT_DFSR_ERROR(statement, part) \
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { statement; }, part))

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The block map of testing::RandomBlockMap: 8 x 8 x 3 m at 0.2 m, origin at 0.
const Vec3 kMapSize(8, 8, 3);
const Vec3 kMapCentre(4, 4, 1.5);

/// A roadmap driven through the real API with every event checked by the oracles.
class CheckedRoadmap {
 public:
  explicit CheckedRoadmap(testing::SmallRoadmap s) : s_(std::move(s)), initial_(rm().graph()) {}

  DynamicRoadmap& rm() { return *s_.roadmap; }
  const testing::SmallRoadmap& small() const { return s_; }

  /// Adds `n` obstacles, not yet placed.
  void AddObstacles(int n) {
    for (int i = 0; i < n; ++i) {
      rm().AddObstacle();
      placed_.emplace_back();
    }
  }
  /// One event: obstacle `o` leaves its pose and takes `pose` (nullopt: leaves), then the
  /// graph is updated; returns the leaves decomposed.
  std::size_t Move(int o, const std::optional<Obb>& pose) {
    rm().Restore(o);
    placed_[static_cast<std::size_t>(o)] = pose;
    const std::size_t n = pose ? rm().Place(o, *pose) : 0;
    rm().UpdateGraph();
    return n;
  }
  /// The oracles after an event: safe against every placed box and every blocked voxel, and
  /// the incremental graph equals the rebuilt one.
  void ExpectChecked(const std::string& where) {
    std::vector<oracle::SafetyViolation> found;
    EXPECT_EQ(
        oracle::ExactDynamicViolations(rm(), placed_, s_.cspace.robot_radius, nullptr, &found), 0U)
        << where << ": a leaf meets a box, depth " << (found.empty() ? 0.0 : found.front().depth)
        << " m";
    std::size_t static_violations = 0;
    for (NodeId id : rm().hierarchy().Leaves())
      static_violations += oracle::ExactStaticViolations(rm().hierarchy()[id].piece, s_.cspace);
    EXPECT_EQ(static_violations, 0U) << where << ": a leaf meets a blocked voxel";
    const GraphDiff d = CompareWithRebuilt(rm());
    EXPECT_TRUE(d.empty()) << where << ": missing " << d.missing_edges << " extra " << d.extra_edges
                           << " doors " << d.door_mismatches << " vertices " << d.missing_vertices
                           << "/" << d.extra_vertices;
  }
  /// Every obstacle leaves; the roadmap must be the initial one.
  void ExpectRestored() {
    for (std::size_t o = 0; o < placed_.size(); ++o) Move(static_cast<int>(o), std::nullopt);
    EXPECT_TRUE(IsRestoredTo(rm(), initial_));
  }
  std::size_t leaves() { return rm().hierarchy().Leaves().size(); }

 private:
  testing::SmallRoadmap s_;
  NavigationGraph initial_;
  std::vector<std::optional<Obb>> placed_;
};

CheckedRoadmap BlockMapRoadmap(std::uint64_t seed = 1) {
  return CheckedRoadmap(testing::BuildSmallRoadmap(seed));
}

Obb Box(const Vec3& c, const Vec3& half, const Mat3& r = Mat3::Identity()) {
  Obb b;
  b.center = c;
  b.half = half;
  b.rotation = r;
  return b;
}

// ---------------------------------------------------------------------------------------------
// Obstacles that cover, miss, straddle or repeat.

TEST(HostileScenes, ObstacleCoveringTheWholeMapLeavesNoLeafAndRestores) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(1);
  ASSERT_GT(c.leaves(), 10U);
  const std::size_t roots = c.rm().hierarchy().root_count();
  EXPECT_EQ(c.Move(0, Box(kMapCentre, Vec3(5, 5, 2))), roots);  // Every root meets it.
  EXPECT_EQ(c.leaves(), 0U);
  EXPECT_EQ(c.rm().graph().edge_count(), 0U);
  c.ExpectChecked("whole-map box");
  c.ExpectRestored();
}

TEST(HostileScenes, ObstacleFarOutsideTheMapDecomposesNothing) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(2);
  const std::size_t before = c.leaves();
  EXPECT_EQ(c.Move(0, Box(Vec3(100, -50, 7), Vec3(1, 1, 1))), 0U);
  // Just beyond a face of the map, inflated box touching it within the robot radius.
  EXPECT_EQ(c.Move(1, Box(Vec3(4, 4, 3.0 + 0.5 + 0.2 + 1e-6), Vec3(1, 1, 0.5))), 0U);
  EXPECT_EQ(c.leaves(), before);
  c.ExpectChecked("outside");
  c.ExpectRestored();
}

TEST(HostileScenes, ObstaclesStraddlingTheMapBoundary) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(3);
  std::size_t decomposed = 0;
  decomposed += c.Move(0, Box(Vec3(0, 4, 1.5), Vec3(0.6, 0.6, 0.6)));              // A face.
  decomposed += c.Move(1, Box(Vec3(8, 8, 3), Vec3(0.7, 0.7, 0.7)));                // A corner.
  decomposed += c.Move(2, Obb::FromYaw(Vec3(4, 0, 0), 0.7, Vec3(0.5, 2.0, 0.4)));  // Rotated.
  EXPECT_GT(decomposed, 0U);
  c.ExpectChecked("straddling");
  c.ExpectRestored();
}

TEST(HostileScenes, CoincidentObstacles) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(3);
  const Obb pose = Obb::FromYaw(Vec3(3.1, 4.3, 1.2), 0.4, Vec3(0.4, 0.3, 0.6));
  EXPECT_GT(c.Move(0, pose), 0U);
  // The same box again: its leaves lie outside the first's, so it meets none.
  EXPECT_EQ(c.Move(1, pose), 0U);
  EXPECT_EQ(c.Move(2, pose), 0U);
  c.ExpectChecked("three coincident boxes");
  // The first leaves: the others decompose the restored nodes again.
  EXPECT_EQ(c.Move(0, std::nullopt), 0U);
  EXPECT_GT(c.rm().last_counters().decomposed, 0U);
  c.ExpectChecked("two coincident boxes after the first left");
  c.ExpectRestored();
}

TEST(HostileScenes, SixtyFourObstaclesOnOnePolytope) {
  // 64 obstacles, every one on the largest root, four of them placed at any time (each event
  // withdraws the oldest and places the next). All 64 at once is not a scene the paper's
  // decomposition can serve: its pieces overlap, so a box in the overlap of k leaves cuts all k,
  // and on this root the leaves grew about 1.35 times per box (3350 leaves and 1.5 million
  // edges after 13 boxes; docs/MEASUREMENTS.md) - a finding, not a defect of this code.
  CheckedRoadmap c = BlockMapRoadmap();
  const Hierarchy& h = c.rm().hierarchy();
  NodeId big = 0;
  for (NodeId r = 0; r < static_cast<NodeId>(h.root_count()); ++r)
    if (h[r].piece.geometry.volume > h[big].piece.geometry.volume) big = r;
  const Piece root = h[big].piece;
  constexpr int kObstacles = 64, kAtOnce = 4;
  c.AddObstacles(kObstacles);
  Rng rng(64);
  std::size_t decomposed = 0;
  for (int o = 0; o < kObstacles; ++o) {
    Vec3 p;
    do {
      const Aabb& b = root.geometry.aabb;
      p = Vec3(rng.Uniform(b.lo.x(), b.hi.x()), rng.Uniform(b.lo.y(), b.hi.y()),
               rng.Uniform(b.lo.z(), b.hi.z()));
    } while (!root.poly.Contains(p));
    if (o >= kAtOnce) c.Move(o - kAtOnce, std::nullopt);
    decomposed +=
        c.Move(o, Obb::FromYaw(p, rng.Uniform(-3, 3), Vec3::Constant(rng.Uniform(0.01, 0.1))));
    if (o % 16 == 15) c.ExpectChecked("after obstacle " + std::to_string(o));
  }
  EXPECT_GE(decomposed, static_cast<std::size_t>(kObstacles));  // Each meets the root's leaves.
  c.ExpectRestored();
}

// ---------------------------------------------------------------------------------------------
// Extents.

TEST(HostileScenes, ZeroExtentIsRefused) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(1);
  EXPECT_DFSR_ERROR(c.Move(0, Box(kMapCentre, Vec3(0.3, 0.0, 0.3))), "half-extent 1 = 0");
  EXPECT_DFSR_ERROR(c.Move(0, Box(kMapCentre, Vec3(-0.3, 0.3, 0.3))), "must be finite and > 0");
  EXPECT_FALSE(c.rm().InflatedPose(0).has_value());  // A refused pose leaves it unplaced.
  c.ExpectRestored();
}

TEST(HostileScenes, TinyAndHugeExtents) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(2);
  // 1e-9 m, at the centroid of a root: the inflated box is the robot's own cube.
  const Vec3 inside = c.rm().hierarchy()[0].piece.geometry.centroid;
  EXPECT_GT(c.Move(0, Box(inside, Vec3::Constant(1e-9))), 0U);
  c.ExpectChecked("1e-9 m box");
  // 1e3 m: covers everything.
  c.Move(1, Obb::FromYaw(Vec3(-300, 200, 0), 0.3, Vec3(1e3, 1e3, 1e3)));
  EXPECT_EQ(c.leaves(), 0U);
  c.ExpectChecked("1e3 m box");
  // A 1e3 m slab whose face runs through the map.
  c.Move(1, Obb::FromYaw(Vec3(4, 4 - 1e3 - 0.1, 1.5), 0.0, Vec3(1e3, 1e3, 1e3)));
  EXPECT_GT(c.leaves(), 0U);
  c.ExpectChecked("1e3 m slab");
  c.ExpectRestored();
}

// ---------------------------------------------------------------------------------------------
// Rotations near the edge of orthonormal.

TEST(HostileScenes, NearSingularRotations) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(4);
  // A quaternion off unit by 1e-12 (Eigen's matrix assumes unit).
  Eigen::Quaterniond q(0.9, 0.1, -0.3, 0.2);
  q.normalize();
  q.coeffs() *= 1.0 + 1e-12;
  c.Move(0, Box(Vec3(2.5, 2.5, 1.2), Vec3(0.4, 0.6, 0.5), q.toRotationMatrix()));
  // A rotation by 1e-9 rad about an oblique axis.
  const Mat3 tiny = Eigen::AngleAxisd(1e-9, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  c.Move(1, Box(Vec3(5.5, 2.5, 1.4), Vec3(0.5, 0.4, 0.7), tiny));
  // Nearly degenerate but accepted: columns skewed and stretched by just under the
  // orthonormality tolerance (1e-6), on a large box where the skew moves corners by 1e-6 m.
  Mat3 skewed = Eigen::AngleAxisd(0.6, Vec3(0.2, 0.3, 1).normalized()).toRotationMatrix();
  skewed.col(0) += 4e-7 * skewed.col(1);
  skewed.col(2) *= 1.0 + 4e-7;
  c.Move(2, Box(Vec3(2.5, 5.5, 1.5), Vec3(1.2, 0.8, 1.0), skewed));
  // A reflection is orthonormal: the same box.
  Mat3 mirror = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  mirror.col(1) *= -1.0;
  c.Move(3, Box(Vec3(5.5, 5.5, 1.0), Vec3(0.5, 0.5, 0.5), mirror));
  c.ExpectChecked("near-singular rotations");
  // Beyond the tolerance: refused, naming the defect.
  Mat3 bad = Mat3::Identity();
  bad(0, 1) = 1e-3;
  EXPECT_DFSR_ERROR(c.Move(0, Box(kMapCentre, Vec3::Constant(0.5), bad)), "not orthonormal");
  Mat3 singular = Mat3::Identity();
  singular.col(2) = singular.col(1);
  EXPECT_DFSR_ERROR(c.Move(0, Box(kMapCentre, Vec3::Constant(0.5), singular)), "not orthonormal");
  c.ExpectRestored();
}

TEST(HostileScenes, SkewedRotationBoxIsTheBoxOfItsRows) {
  // A rotation 9e-7 off orthonormal (accepted: the tolerance is 1e-6) whose columns are the
  // face normals: the box is {|R^T (x - c)| <= half}, which reaches 2 * 9e-7 * 2 m beyond
  // c + R (+-half) in x. A root just beyond x = 2 meets it in a ball of radius ~7e-7 m; judged
  // by the corners c + R (+-half) it looked separated and was never decomposed.
  variants::RegisterBuiltinVariants();
  const double s = 9e-7;
  Mat3 skewed = Mat3::Identity();
  skewed(1, 0) = s;  // Column 0 = (1, s, 0).
  const Obb pose = Box(Vec3::Zero(), Vec3::Constant(2.0), skewed);
  ASSERT_NO_THROW(pose.Validate());
  std::vector<Piece> roots{
      Piece::FromPolytope(Polytope::FromAabb(Aabb{Vec3(2 + 3e-7, -2.5, -1), Vec3(4, -1, 1)}))};
  RoadmapOptions ro;
  ro.robot_radius = 0.0;
  DynamicRoadmap rm(std::move(roots), variants::StabbingIndexes().Create("brute"),
                    variants::RedundancyChecks().Create("vertex"),
                    variants::GraphUpdaters().Create("prior"), ro);
  rm.BuildGraph();
  // The reference depth, from the rows alone (CGAL's exact LP, no corners involved).
  const auto faces = pose.Faces();
  EXPECT_GT(oracle::ExactDepth(rm.hierarchy()[0].piece.poly.rows(), faces), 5e-7);
  const int o = rm.AddObstacle();
  EXPECT_EQ(rm.Place(o, pose), 1U);
  rm.UpdateGraph();
  for (NodeId id : rm.hierarchy().Leaves())
    EXPECT_LE(oracle::ExactDepth(rm.hierarchy()[id].piece.poly.rows(), faces),
              oracle::kSafetyBallRadius)
        << "leaf " << id;
  const std::vector<std::optional<Obb>> placed{pose};
  EXPECT_EQ(oracle::ExactDynamicViolations(rm, placed, 0.0), 0U);
  // The bounds and corners are the rows' box too.
  for (const Vec3& v : pose.Corners())
    EXPECT_LE(pose.AsPolytope().MaxViolation(v), 1e-12) << v.transpose();
  EXPECT_NEAR(pose.Bounds().hi.x(), 2.0 + s * 2.0, 1e-12);  // x = 2 - s y at y = -2.
}

TEST(HostileScenes, NonFinitePosesAreRefused) {
  CheckedRoadmap c = BlockMapRoadmap();
  c.AddObstacles(1);
  EXPECT_DFSR_ERROR(c.Move(0, Box(Vec3(kNaN, 1, 1), Vec3::Constant(0.5))), "centre is not finite");
  EXPECT_DFSR_ERROR(c.Move(0, Box(Vec3(1, kInf, 1), Vec3::Constant(0.5))), "centre is not finite");
  Mat3 r = Mat3::Identity();
  r(1, 1) = kNaN;
  EXPECT_DFSR_ERROR(c.Move(0, Box(kMapCentre, Vec3::Constant(0.5), r)), "rotation is not finite");
  EXPECT_DFSR_ERROR(c.Move(0, Box(kMapCentre, Vec3(0.5, kInf, 0.5))), "half-extent 1");
  EXPECT_DFSR_ERROR(c.Move(0, Box(kMapCentre, Vec3(kNaN, 0.5, 0.5))), "half-extent 0");
  EXPECT_FALSE(c.rm().InflatedPose(0).has_value());
  // The roadmap still works after the refusals.
  EXPECT_GT(c.Move(0, Box(kMapCentre, Vec3::Constant(0.5))), 0U);
  c.ExpectChecked("after refused poses");
  c.ExpectRestored();
}

// ---------------------------------------------------------------------------------------------
// Maps: nothing free, nothing blocked, far from the origin.

TEST(HostileScenes, MapWithNoFreeVoxelIsRefused) {
  variants::RegisterBuiltinVariants();
  const OccupancyGrid full(Index3(10, 10, 5), Vec3::Zero(), 0.2, Cell::kOccupied);
  const CspaceMap cs = CspaceMap::Build(full, 0.2);
  auto gen = variants::SeedGenerators().Create("rils");
  EXPECT_DFSR_ERROR(Polyhedronize(cs, *gen, {}), "no free c-space voxel");
  // Free voxels that the robot's dilation closes.
  OccupancyGrid narrow(Index3(10, 10, 5), Vec3::Zero(), 0.2, Cell::kOccupied);
  narrow.set(5, 5, 2, Cell::kFree);
  EXPECT_DFSR_ERROR(Polyhedronize(CspaceMap::Build(narrow, 0.2), *gen, {}),
                    "no free c-space voxel");
}

TEST(HostileScenes, MapWithNoObstacle) {
  PolyhedronizationOptions po;
  po.seed = 3;
  const OccupancyGrid empty(Index3(30, 25, 10), Vec3::Zero(), 0.2, Cell::kFree);
  CheckedRoadmap c(
      testing::BuildRoadmap(CspaceMap::Build(empty, 0.2), po, "prior", "iris", "brute", "vertex"));
  EXPECT_GT(c.small().poly.coverage, 0.89);
  c.AddObstacles(2);
  EXPECT_GT(c.Move(0, Obb::FromYaw(Vec3(3, 2.5, 1), 0.3, Vec3(0.5, 0.5, 1.5))), 0U);
  EXPECT_GT(c.Move(1, Obb::FromYaw(Vec3(5.9, 4.9, 1.9), 1.0, Vec3(0.5, 0.5, 0.5))), 0U);
  c.ExpectChecked("obstacle-free map");
  c.ExpectRestored();
}

/// The block map of `seed` with its origin moved to `origin`.
OccupancyGrid ShiftedBlockMap(std::uint64_t seed, const Vec3& origin) {
  const OccupancyGrid g = testing::RandomBlockMap(seed);
  OccupancyGrid shifted(g.dims(), origin, g.resolution());
  for (std::size_t i = 0; i < g.size(); ++i) shifted.set(i, g.at(i));
  return shifted;
}

TEST(HostileScenes, MapFarFromTheOriginIsRefusedByTheKernel) {
  // Georeferenced coordinates (UTM-like): beyond the LP's variable box (LpOptions::bound), so
  // no polytope could be computed there. Refused, naming the map's bounds and the fix.
  variants::RegisterBuiltinVariants();
  const CspaceMap cs = CspaceMap::Build(ShiftedBlockMap(1, Vec3(5e5, 4e6, 100)), 0.2);
  auto gen = variants::SeedGenerators().Create("rils");
  EXPECT_DFSR_ERROR(Polyhedronize(cs, *gen, {}), "local frame");
  // The roadmap refuses roots beyond the range; at 4000 km a polytope's geometry cannot even be
  // computed (its vertex LPs are boxed to 1e4 m), so such a root is refused as empty.
  auto make = [](const Vec3& lo, const char* part) {
    std::vector<Piece> roots{Piece::FromPolytope(Polytope::FromAabb(Aabb{lo, lo + Vec3(1, 1, 1)}))};
    EXPECT_DFSR_ERROR(DynamicRoadmap(std::move(roots), variants::StabbingIndexes().Create("brute"),
                                     variants::RedundancyChecks().Create("vertex"),
                                     variants::GraphUpdaters().Create("prior")),
                      part);
  };
  make(Vec3(7000, 10, 10), "local frame");
  make(Vec3(5e5, 4e6, 100), "root polytope is empty");
}

class HostileMapFiles : public testing::ScratchDir {};

TEST_F(HostileMapFiles, MapFileFarFromTheOriginLoadsShiftedToTheSameRoadmap) {
  // A raw voxel file at (5e5, 4e6, 100) m: LoadMap moves it to a local frame and reports the
  // shift; the roadmap is then that of the same cells at the origin.
  const std::string path = Path("far.voxels");
  const Vec3 origin(5e5, 4e6, 100);
  datasets::WriteVoxelFile(path, ShiftedBlockMap(1, origin));
  datasets::MapLoadInfo info;
  const OccupancyGrid loaded = datasets::LoadMap(path, {}, &info);
  EXPECT_EQ(info.shift, origin);
  EXPECT_EQ(loaded.origin(), Vec3::Zero());
  EXPECT_EQ(loaded.Checksum(), testing::RandomBlockMap(1).Checksum());
  // A map near the origin is read in its own frame.
  const std::string near = Path("near.voxels");
  datasets::WriteVoxelFile(near, ShiftedBlockMap(1, Vec3(-3, 2, -1)));
  const OccupancyGrid kept = datasets::LoadMap(near, {}, &info);
  EXPECT_EQ(info.shift, Vec3::Zero());
  EXPECT_EQ(kept.origin(), Vec3(-3, 2, -1));
}

TEST(HostileScenes, MapAwayFromTheOriginWithinRangeIsSafe) {
  // 3 km off: inside the LP's range, the same checks hold.
  PolyhedronizationOptions po;
  po.seed = 1;
  po.target_coverage = 0.85;
  po.box_half = Vec3(1.5, 1.5, 1.5);
  const Vec3 origin(3000, -2500, 120);
  CheckedRoadmap c(testing::BuildRoadmap(CspaceMap::Build(ShiftedBlockMap(1, origin), 0.2), po,
                                         "prior", "rils", "brute", "vertex"));
  EXPECT_GT(c.small().poly.coverage, 0.84);
  c.AddObstacles(2);
  EXPECT_GT(c.Move(0, Obb::FromYaw(origin + Vec3(3, 4, 1), 0.5, Vec3(0.5, 0.4, 0.8))), 0U);
  EXPECT_GT(c.Move(1, Obb::FromYaw(origin + Vec3(6, 2, 2), 2.0, Vec3(0.3, 0.4, 0.8))), 0U);
  c.ExpectChecked("3 km off the origin");
  c.ExpectRestored();
}

// ---------------------------------------------------------------------------------------------
// Seeds and polytopes.

TEST(HostileScenes, SeedsOnVoxelFacesAreSafeOrRefused) {
  variants::RegisterBuiltinVariants();
  const CspaceMap cs = CspaceMap::Build(testing::RandomBlockMap(2), 0.2);
  const OccupancyGrid& g = cs.grid;
  const double res = g.resolution();
  int tried = 0, generated = 0;
  for (const std::string& name : variants::SeedGenerators().names()) {
    auto gen = variants::SeedGenerators().Create(name);
    Rng pick(11);
    for (int n = 0; n < 12; ++n) {
      // A free voxel's face, edge or corner point, which may border a blocked voxel.
      std::size_t idx;
      do idx = pick.Below(g.size());
      while (g.IsBlocked(idx));
      const Vec3 lo = g.VoxelBox(g.Unindex(idx).x(), g.Unindex(idx).y(), g.Unindex(idx).z()).lo;
      const Vec3 seeds[] = {lo + Vec3(0, 0.5, 0.5) * res, lo + Vec3(0, 0, 0.5) * res, lo};
      for (const Vec3& seed : seeds) {
        SeedRequest req;
        req.seed = seed;
        req.box = Aabb::Centered(seed, Vec3::Constant(1.5)).Intersection(g.bounds());
        std::optional<Polytope> p;
        try {
          p = gen->Generate(req, cs, pick);
        } catch (const Error& e) {
          ADD_FAILURE() << name << " threw on a seed on a voxel face: " << e.what();
          continue;
        }
        ++tried;
        if (!p) continue;
        ++generated;
        const Piece piece = Piece::FromPolytope(*p);
        EXPECT_EQ(oracle::ExactStaticViolations(piece, cs), 0U) << name << " seed " << seed;
      }
    }
  }
  EXPECT_GT(tried, 0);
  EXPECT_GT(generated, 0);
}

/// A polytope of `m` tangent planes of the sphere (centre, radius): m rows, all irredundant.
Polytope TangentSphere(const Vec3& centre, double radius, int m) {
  Polytope p;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < m; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / m;
    const double r = std::sqrt(1.0 - z * z);
    const Vec3 n(r * std::cos(golden * i), r * std::sin(golden * i), z);
    p.AddRow(n, n.dot(centre) + radius);
  }
  return p;
}

TEST(HostileScenes, PolytopesWithHundredsOfRows) {
  variants::RegisterBuiltinVariants();
  // An obstacle-free map; roots are two overlapping round polytopes of 300 and 600 rows.
  OccupancyGrid empty(Index3(40, 20, 20), Vec3::Zero(), 0.2, Cell::kFree);
  const CspaceMap cs = CspaceMap::Build(empty, 0.0);
  std::vector<Piece> roots;
  for (const auto& [centre, rows] :
       {std::pair{Vec3(2, 2, 2), 300}, std::pair{Vec3(4.8, 2, 2), 600}}) {
    Piece p = Piece::FromPolytope(TangentSphere(centre, 1.6, rows));
    ASSERT_FALSE(p.empty());
    EXPECT_GT(p.poly.size(), static_cast<std::size_t>(rows) * 9 / 10);
    EXPECT_EQ(oracle::ExactStaticViolations(p, cs), 0U);
    roots.push_back(std::move(p));
  }
  for (const std::string& redundancy : variants::RedundancyChecks().names()) {
    RoadmapOptions ro;
    ro.robot_radius = 0.0;
    testing::SmallRoadmap s;
    s.cspace = cs;
    s.roadmap = std::make_unique<DynamicRoadmap>(roots, variants::StabbingIndexes().Create("brute"),
                                                 variants::RedundancyChecks().Create(redundancy),
                                                 variants::GraphUpdaters().Create("prior"), ro);
    s.roadmap->BuildGraph();
    ASSERT_EQ(s.roadmap->graph().edge_count(), 1U);  // The two balls overlap.
    CheckedRoadmap c(std::move(s));
    c.AddObstacles(3);
    c.Move(0, Obb::FromYaw(Vec3(3.4, 2, 2), 0.2, Vec3(0.2, 0.3, 2.5)));    // Between them.
    c.Move(1, Obb::FromYaw(Vec3(2, 2, 2), 0.7, Vec3(0.5, 0.5, 0.5)));      // Inside one.
    c.Move(2, Obb::FromYaw(Vec3(4.8, 3.5, 2), 1.1, Vec3(0.4, 0.4, 0.4)));  // On a rim.
    c.ExpectChecked("round roots, " + redundancy);
    c.ExpectRestored();
  }
}

}  // namespace
}  // namespace dfsr
