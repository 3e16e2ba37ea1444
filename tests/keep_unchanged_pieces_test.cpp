// keep_unchanged_pieces (RoadmapOptions, the switch of the same name): a restored node cut
// again in the same update keeps each former leaf whose parent and cutting plane are
// bit-identical. The tests: a box translated along its own x axis keeps the 4 pieces of its
// ±y and ±z faces (their ids and edges) and makes 2 new ones; a rotated or diagonal motion
// keeps only the pieces whose planes did not move, bit for bit; and with every updater, the
// switch on gives the same leaves and graph as off (compared by the leaves' rows, since ids
// differ), equal to the rebuilt graph after every event and to the initial one at the end.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "dfsr/roadmap/oracles.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

// A leaf named by the bits of its rows: two roadmaps that number the same leaves differently
// still give the same key.
using LeafKey = std::vector<std::uint64_t>;
LeafKey KeyOf(const Hierarchy& h, NodeId id) {
  LeafKey k;
  for (const Halfspace& r : h[id].piece.poly.rows())
    for (double v : {r.n.x(), r.n.y(), r.n.z(), r.d}) k.push_back(std::bit_cast<std::uint64_t>(v));
  return k;
}

struct Canonical {
  std::multiset<LeafKey> leaves;
  std::multiset<std::pair<LeafKey, LeafKey>> edges;
};
Canonical CanonicalOf(const DynamicRoadmap& r) {
  const Hierarchy& h = r.hierarchy();
  Canonical out;
  for (NodeId id : h.Leaves()) {
    out.leaves.insert(KeyOf(h, id));
    for (const GraphEdge& e : r.graph().Neighbors(id)) {
      LeafKey a = KeyOf(h, id), b = KeyOf(h, e.other);
      if (b < a) std::swap(a, b);
      out.edges.insert({a, b});
    }
  }
  return out;
}

// A box with the exact rotation `rotation` (no trig: its face planes are exact functions of the
// centre), so a translation along one of its axes leaves the other axes' planes bit-identical.
Obb Box(const Vec3& center, const Mat3& rotation, const Vec3& half) {
  Obb b;
  b.center = center;
  b.rotation = rotation;
  b.half = half;
  return b;
}
Mat3 QuarterTurn() {
  Mat3 r;
  r << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return r;
}

// Two overlapping box roots side by side; the obstacle stays inside the first, so its pieces
// have edges to the second, which never changes.
std::unique_ptr<DynamicRoadmap> TwoRoots(const std::string& updater, bool keep) {
  variants::RegisterBuiltinVariants();
  std::vector<Piece> roots;
  for (const Aabb& b : {Aabb{Vec3(0, 0, 0), Vec3(6, 10, 4)}, Aabb{Vec3(4, 0, 0), Vec3(10, 10, 4)}})
    roots.push_back(Piece::FromPolytope(Polytope::FromAabb(b)));
  RoadmapOptions ro;
  ro.keep_unchanged_pieces = keep;
  auto rm = std::make_unique<DynamicRoadmap>(
      std::move(roots), variants::StabbingIndexes().Create("brute"),
      variants::RedundancyChecks().Create("vertex"), variants::GraphUpdaters().Create(updater), ro);
  rm->BuildGraph();
  return rm;
}

const GraphEdge* EdgeTo(std::span<const GraphEdge> edges, NodeId other) {
  for (const GraphEdge& e : edges)
    if (e.other == other) return &e;
  return nullptr;
}

// The children of root 0 by the face that cut them.
std::vector<NodeId> PiecesByFace(const DynamicRoadmap& rm) {
  std::vector<NodeId> by_face(6, kNoNode);
  for (NodeId c : rm.hierarchy()[0].children)
    by_face[static_cast<std::size_t>(rm.hierarchy()[c].face)] = c;
  return by_face;
}

TEST(KeepUnchangedPieces, ABoxMovingAlongItsXAxisKeepsFourOfSixPieces) {
  for (const bool quarter : {false, true}) {
    SCOPED_TRACE(quarter ? "box turned a quarter: its x axis is the world's y" : "box along x");
    const Mat3 rot = quarter ? QuarterTurn() : Mat3::Identity();
    auto rm = TwoRoots("prior", true);
    const int o = rm->AddObstacle();
    const Vec3 half(0.4, 0.3, 0.5);
    rm->Place(o, Box(Vec3(2, 5, 2), rot, half));
    rm->UpdateGraph();
    const std::vector<NodeId> before = PiecesByFace(*rm);
    ASSERT_EQ(std::count(before.begin(), before.end(), kNoNode), 0) << "all six pieces exist";
    std::vector<std::vector<GraphEdge>> edges_before;
    for (NodeId c : before) {
      const auto n = rm->graph().Neighbors(c);
      edges_before.emplace_back(n.begin(), n.end());
    }
    // Along the box's own x axis (rot.col(0)), by a step that keeps the centre's other
    // coordinates exact.
    rm->Restore(o);
    rm->Place(o, Box(Vec3(2, 5, 2) + 0.125 * rot.col(0), rot, half));
    EXPECT_EQ(rm->last_counters().pieces_unchanged, 4U);
    rm->UpdateGraph();
    const std::vector<NodeId> after = PiecesByFace(*rm);
    int kept_edges = 0;
    for (int k = 0; k < 6; ++k) {
      SCOPED_TRACE("face " + std::to_string(k));
      const auto ks = static_cast<std::size_t>(k);
      ASSERT_NE(after[ks], kNoNode);
      if (k < 2) {
        EXPECT_NE(after[ks], before[ks]) << "the ±x pieces moved: new nodes";
        continue;
      }
      EXPECT_EQ(after[ks], before[ks]) << "the ±y and ±z pieces are the same nodes";
      // Their edge to the unchanged root 1 is the one they had, door and all.
      const GraphEdge* now = EdgeTo(rm->graph().Neighbors(after[ks]), 1);
      const GraphEdge* then = EdgeTo(edges_before[ks], 1);
      ASSERT_EQ(now == nullptr, then == nullptr);
      if (now == nullptr) continue;  // A piece on the far side from root 1.
      ++kept_edges;
      EXPECT_EQ(now->door, then->door);
      EXPECT_EQ(now->width, then->width);
    }
    EXPECT_GE(kept_edges, 3) << "most kept pieces reach root 1";
    EXPECT_TRUE(CompareWithRebuilt(*rm).empty());
  }
}

// The roadmap of the small random block map 1 (rils roots, many neighbours per leaf).
std::unique_ptr<DynamicRoadmap> BlockMap(const std::string& updater, bool keep) {
  PolyhedronizationOptions po;
  po.seed = 1;
  po.target_coverage = 0.85;
  po.box_half = Vec3(1.5, 1.5, 1.5);
  RoadmapOptions ro;
  ro.keep_unchanged_pieces = keep;
  return testing::BuildRoadmap(CspaceMap::Build(testing::RandomBlockMap(1), 0.2), po, updater,
                               "rils", "brute", "vertex", ro)
      .roadmap;
}

using Factory = std::unique_ptr<DynamicRoadmap> (*)(const std::string&, bool);

// How an event's poses reach the roadmap: one obstacle per update; all restored, then all
// placed, in one update; or per obstacle (one update each) restored and placed at the previous
// pose, then restored and placed at the new one, so that a leaf revived in the update is
// deleted again (its newer former-leaf entry must win, or the revival throws).
enum class Ticks { kOneObstacle, kBatched, kTwicePerUpdate };

// Runs `poses[event][obstacle]` on a roadmap with the switch on and one with it off: after
// every event the same leaves (bit for bit) and edges, each graph equal to its rebuilt graph;
// after every obstacle has left, the initial roadmap. Returns the pieces kept unchanged.
std::size_t ExpectSameAsOff(Factory make, const std::string& updater,
                            const std::vector<std::vector<Obb>>& poses, Ticks ticks) {
  std::unique_ptr<DynamicRoadmap> rms[2];
  std::vector<NavigationGraph> initial;
  for (int i = 0; i < 2; ++i) {
    rms[i] = make(updater, i == 0);
    initial.push_back(rms[i]->graph());
  }
  std::size_t unchanged = 0;
  const std::size_t obstacles = poses.front().size();
  for (auto& rm : rms)
    for (std::size_t o = 0; o < obstacles; ++o) rm->AddObstacle();
  std::vector<int> ids(obstacles);
  for (std::size_t o = 0; o < obstacles; ++o) ids[o] = static_cast<int>(o);
  for (std::size_t event = 0; event < poses.size(); ++event) {
    for (int i = 0; i < 2; ++i) {
      DynamicRoadmap& rm = *rms[i];
      if (ticks == Ticks::kBatched) {
        rm.Restore(std::span<const int>(ids));
        for (std::size_t o = 0; o < obstacles; ++o) {
          rm.Place(ids[o], poses[event][o]);
          if (i == 0) unchanged += rm.last_counters().pieces_unchanged;
        }
        rm.UpdateGraph();
      } else {
        for (std::size_t o = 0; o < obstacles; ++o) {
          if (ticks == Ticks::kTwicePerUpdate) {
            rm.Restore(ids[o]);
            rm.Place(ids[o], poses[event == 0 ? 0 : event - 1][o]);
            if (i == 0) unchanged += rm.last_counters().pieces_unchanged;
          }
          rm.Restore(ids[o]);
          rm.Place(ids[o], poses[event][o]);
          if (i == 0) unchanged += rm.last_counters().pieces_unchanged;
          rm.UpdateGraph();
        }
      }
      const GraphDiff d = CompareWithRebuilt(rm);
      EXPECT_TRUE(d.empty()) << (i == 0 ? "on" : "off") << ", event " << event << ": missing "
                             << d.missing_edges << " extra " << d.extra_edges << " doors "
                             << d.door_mismatches;
    }
    const Canonical on = CanonicalOf(*rms[0]), off = CanonicalOf(*rms[1]);
    EXPECT_EQ(on.leaves, off.leaves) << "event " << event;
    EXPECT_EQ(on.edges, off.edges) << "event " << event;
    EXPECT_EQ(rms[1]->last_counters().pieces_unchanged, 0U);
  }
  for (int i = 0; i < 2; ++i) {
    rms[i]->Restore(std::span<const int>(ids));
    rms[i]->UpdateGraph();
    EXPECT_TRUE(IsRestoredTo(*rms[i], initial[static_cast<std::size_t>(i)]));
  }
  return unchanged;
}

// Two boxes: one moving along its own x axis (world x, in root 0 of TwoRoots), one turned a
// quarter moving along its own x axis (world y, in root 1), both moving up at one event and
// back down at the next (then only the ±x and ±y pieces stay). On the block map they cut
// pieces of each other's pieces: a restored node is cut again by the box that stays first,
// so there less is kept.
std::vector<std::vector<Obb>> AxisMotions() {
  std::vector<std::vector<Obb>> poses;
  for (int t = 0; t < 8; ++t) {
    const double z = t == 5 ? 2.25 : 2.0;
    poses.push_back({Box(Vec3(1.5 + 0.125 * t, 5, z), Mat3::Identity(), Vec3(0.4, 0.3, 0.5)),
                     Box(Vec3(7.0, 2 + 0.25 * t, z), QuarterTurn(), Vec3(0.3, 0.4, 0.6))});
  }
  return poses;
}

class KeepUnchangedPiecesOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(KeepUnchangedPiecesOracle, SameLeavesAndGraphAsOffAndRestores) {
  for (const Factory make : {&TwoRoots, &BlockMap})
    for (const Ticks ticks : {Ticks::kOneObstacle, Ticks::kBatched, Ticks::kTwicePerUpdate}) {
      SCOPED_TRACE(std::string(make == &TwoRoots ? "two roots" : "block map") +
                   (ticks == Ticks::kBatched          ? ", batched ticks"
                    : ticks == Ticks::kTwicePerUpdate ? ", each obstacle placed twice an update"
                                                      : ", one obstacle per event"));
      const std::size_t unchanged = ExpectSameAsOff(make, GetParam(), AxisMotions(), ticks);
      EXPECT_GT(unchanged, 20U) << "the switch should keep pieces of boxes moving along an axis";
    }
}

INSTANTIATE_TEST_SUITE_P(EveryUpdater, KeepUnchangedPiecesOracle, ::testing::ValuesIn([] {
                           variants::RegisterBuiltinVariants();
                           std::vector<std::string> u = variants::GraphUpdaters().names();
                           u.push_back("prior(skip_opposite=false)");
                           u.push_back("prior(reuse_doors=false)");
                           return u;
                         }()),
                         [](const auto& p) {
                           std::string n = p.param;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// A box turned about z (yaw changes, centre fixed) keeps only its ±z pieces: the planes of the
// other faces turn. A box moving diagonally, yaw along the motion as the scenarios move them,
// keeps its ±z pieces and, of the ±y pieces, only those whose plane the rounding of n·c left
// bit-identical: the count the faces predict, and the same leaves as off.
TEST(KeepUnchangedPieces, RotatedOrDiagonalMotionKeepsOnlyBitIdenticalPlanes) {
  std::vector<std::vector<Obb>> turning, diagonal;
  std::size_t expected_diagonal = 0;
  const Vec3 half(0.4, 0.3, 0.5);
  const Vec3 dir = Vec3(3, 1, 0).normalized();
  const double yaw = std::atan2(dir.y(), dir.x());
  for (int t = 0; t < 6; ++t) {
    turning.push_back({Obb::FromYaw(Vec3(2, 5, 2), 0.05 * t, half)});
    diagonal.push_back({Obb::FromYaw(Vec3(1.5, 4, 2) + 0.1 * t * dir, yaw, half)});
    if (t > 0) {
      const auto a = diagonal[static_cast<std::size_t>(t - 1)][0].Inflated(0.2).Faces();
      const auto b = diagonal[static_cast<std::size_t>(t)][0].Inflated(0.2).Faces();
      for (std::size_t k = 0; k < 6; ++k)
        if (std::bit_cast<std::uint64_t>(a[k].d) == std::bit_cast<std::uint64_t>(b[k].d) &&
            a[k].n == b[k].n)
          ++expected_diagonal;
    }
  }
  // Every piece of root 0 exists at every pose (the box lies well inside it), so each
  // bit-identical plane is one kept piece.
  EXPECT_EQ(ExpectSameAsOff(&TwoRoots, "prior", turning, Ticks::kOneObstacle), 2U * 5U);
  EXPECT_EQ(ExpectSameAsOff(&TwoRoots, "prior", diagonal, Ticks::kOneObstacle), expected_diagonal);
  EXPECT_GE(expected_diagonal, 2U * 5U) << "the ±z planes do not move";
  EXPECT_LT(expected_diagonal, 4U * 5U) << "rounding should move some ±y plane";
}

// The switch off: no former leaf is kept, whatever the motion.
TEST(KeepUnchangedPieces, OffKeepsNothing) {
  auto rm = TwoRoots("prior", false);
  const int o = rm->AddObstacle();
  for (int t = 0; t < 4; ++t) {
    rm->Restore(o);
    rm->Place(o, Box(Vec3(2 + 0.125 * t, 5, 2), Mat3::Identity(), Vec3(0.4, 0.3, 0.5)));
    EXPECT_EQ(rm->last_counters().pieces_unchanged, 0U);
    rm->UpdateGraph();
  }
}

}  // namespace
}  // namespace dfsr
