// dfsr's shortcuts as switches (bench/switches.hpp): each one off gives the same roadmap and
// graph as on (it is only a shortcut), the paper's update protocol gives the graph of the
// merged one, the table's errors name the problem, and the named configurations set them.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dfsr/bench/matrix.hpp"
#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/switches.hpp"
#include "dfsr/roadmap/oracles.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

using bench::Switches;
using bench::SwitchInfo;

Obb RandomPose(Rng& rng, const Vec3& size) {
  const Vec3 c(rng.Uniform(0, size.x()), rng.Uniform(0, size.y()), rng.Uniform(0, size.z()));
  const Vec3 half(rng.Uniform(0.15, 0.6), rng.Uniform(0.15, 0.6), rng.Uniform(0.15, 1.0));
  return Obb::FromYaw(c, rng.Uniform(-3.14159, 3.14159), half);
}

// The switches that act inside the roadmap (the other two act in the scenario runner and are
// tested below and in the scenario tests).
bool KernelSwitch(const SwitchInfo& s) {
  return std::string(s.name) != "merged_updates" && std::string(s.name) != "true_obb";
}

// The leaves of two roadmaps are the same nodes with the same rows (to rounding).
::testing::AssertionResult SameLeaves(const DynamicRoadmap& a, const DynamicRoadmap& b) {
  const std::vector<NodeId> la = a.hierarchy().Leaves(), lb = b.hierarchy().Leaves();
  if (la != lb)
    return ::testing::AssertionFailure() << la.size() << " vs " << lb.size() << " leaves";
  for (NodeId id : la) {
    const Polytope& pa = a.hierarchy()[id].piece.poly;
    const Polytope& pb = b.hierarchy()[id].piece.poly;
    if (pa.size() != pb.size())
      return ::testing::AssertionFailure()
             << "leaf " << id << ": " << pa.size() << " vs " << pb.size() << " rows";
    for (std::size_t i = 0; i < pa.size(); ++i)
      if ((pa.row(i).n - pb.row(i).n).norm() > 1e-9 || std::abs(pa.row(i).d - pb.row(i).d) > 1e-9)
        return ::testing::AssertionFailure() << "leaf " << id << " row " << i << " differs";
  }
  return ::testing::AssertionSuccess();
}

// Runs the same events on a roadmap with every switch on and one with `off` off; after every
// event both have the same leaves and the same graph (doors: equally valid largest-ball
// centres), and each equals its rebuilt graph. `pairs`, if given, gets the door pairs each
// roadmap asked its door builder about (on, off).
void ExpectSameRoadmap(const std::string& off, std::array<std::size_t, 2>* pairs = nullptr) {
  const datasets::Scenario sc = testing::ReducedCluster();
  bench::RunConfig on_cfg, off_cfg;
  bench::SwitchNamed(off).set(off_cfg, false);
  ASSERT_FALSE(bench::SwitchNamed(off).get(off_cfg));
  auto a = testing::BuildClusterRoadmap(sc, on_cfg.roadmap);
  auto b = testing::BuildClusterRoadmap(sc, off_cfg.roadmap);
  DynamicRoadmap& ra = *a.roadmap;
  DynamicRoadmap& rb = *b.roadmap;
  ASSERT_TRUE(CompareGraphs(ra.graph(), rb.graph(), 1e-9, &rb.hierarchy()).empty());
  const Vec3 size = sc.map.bounds().hi - sc.map.bounds().lo;
  Rng rng(11);
  std::vector<int> ids;
  for (int i = 0; i < 3; ++i) {
    ids.push_back(ra.AddObstacle());
    rb.AddObstacle();
  }
  std::size_t decomposed = 0;
  for (int event = 0; event < 16; ++event) {
    const int o = ids[static_cast<std::size_t>(event) % ids.size()];
    Obb pose = RandomPose(rng, size);
    pose.center += sc.map.bounds().lo;
    for (DynamicRoadmap* r : {&ra, &rb}) {
      r->Restore(o);
      decomposed += r->Place(o, pose);
      r->UpdateGraph();
    }
    ASSERT_TRUE(SameLeaves(ra, rb)) << off << ", event " << event;
    const GraphDiff d = CompareGraphs(ra.graph(), rb.graph(), 1e-9, &rb.hierarchy());
    ASSERT_TRUE(d.empty()) << off << ", event " << event << ": missing " << d.missing_edges
                           << " extra " << d.extra_edges << " doors " << d.door_mismatches;
    if (event % 4 == 3) {
      ASSERT_TRUE(CompareWithRebuilt(rb).empty()) << off << ", event " << event;
    }
  }
  EXPECT_GT(decomposed, 20U) << "too few decompositions to mean anything";
  if (pairs != nullptr) *pairs = {ra.doors().counters().pairs, rb.doors().counters().pairs};
}

TEST(Switches, EachKernelSwitchOffGivesTheSameRoadmapAndGraph) {
  std::size_t tested = 0;
  for (const SwitchInfo& s : Switches()) {
    if (!KernelSwitch(s)) continue;
    SCOPED_TRACE(s.name);
    ExpectSameRoadmap(s.name);
    ++tested;
  }
  EXPECT_GE(tested, 9U);
}

TEST(Switches, OppositeAnyParentOffAsksAboutPairsOfDifferentParents) {
  // Off, only siblings on opposite faces are skipped (the paper's): pieces of two leaves cut
  // by one box on opposite faces now reach the door builder, with the same graph.
  std::array<std::size_t, 2> pairs{};
  ExpectSameRoadmap("opposite_any_parent", &pairs);
  EXPECT_GT(pairs[1], pairs[0]) << "no pair of cousins on opposite faces was skipped";
}

TEST(Switches, TransientAabbFilterOnAsksAboutMorePairs) {
  // On, transient leaves' candidates pass by their AABBs alone, so the splits' batches ask the
  // door builder about the pairs the face scan would have rejected, with the same graph.
  std::array<std::size_t, 2> pairs{};
  ExpectSameRoadmap("transient_aabb_filter", &pairs);
  EXPECT_GT(pairs[0], pairs[1]) << "no candidate edge passed the AABB test alone";
}

TEST(Switches, EveryKernelSwitchOffChangesTheRoadmapOptions) {
  // A switch whose setter wrote nothing would pass the test above vacuously.
  for (const SwitchInfo& s : Switches()) {
    if (!KernelSwitch(s)) continue;
    bench::RunConfig c;
    s.set(c, false);
    const RoadmapOptions d;
    const bool changed = c.roadmap.active_set_lp != d.active_set_lp ||
                         c.roadmap.lp_certificates != d.lp_certificates ||
                         c.roadmap.clip_pieces != d.clip_pieces ||
                         c.roadmap.skip_transient_lps != d.skip_transient_lps ||
                         c.roadmap.transient_aabb_filter != d.transient_aabb_filter ||
                         c.roadmap.opposite_any_parent != d.opposite_any_parent ||
                         c.roadmap.keep_unchanged_pieces != d.keep_unchanged_pieces ||
                         c.roadmap.doors.root_graph != d.doors.root_graph ||
                         c.roadmap.doors.active_set_lp != d.doors.active_set_lp ||
                         c.roadmap.doors.prefilter != d.doors.prefilter ||
                         c.roadmap.doors.row_trimming != d.doors.row_trimming ||
                         c.roadmap.doors.via_reuse != d.doors.via_reuse ||
                         c.roadmap.doors.warm_start != d.doors.warm_start ||
                         c.roadmap.doors.warm_certificate != d.doors.warm_certificate;
    EXPECT_TRUE(changed) << s.name;
  }
}

// warm_door_lps and warm_door_certificate act where a box moves a little between events
// (random poses, above, seldom give them a guess): one box creeping along x, with `off` on and
// off (and `base_off` off in both), gives the same leaves and graph after every event, equal to
// the rebuilt graph. Returns the door counters of the roadmap with `off` on and off.
std::array<DoorBuilder::Counters, 2> CreepingBox(const std::string& off,
                                                 const std::string& base_off = "") {
  const datasets::Scenario sc = testing::ReducedCluster();
  bench::RunConfig on_cfg, off_cfg;
  if (!base_off.empty()) {
    bench::SwitchNamed(base_off).set(on_cfg, false);
    bench::SwitchNamed(base_off).set(off_cfg, false);
  }
  bench::SwitchNamed(off).set(off_cfg, false);
  auto a = testing::BuildClusterRoadmap(sc, on_cfg.roadmap);
  auto b = testing::BuildClusterRoadmap(sc, off_cfg.roadmap);
  DynamicRoadmap& ra = *a.roadmap;
  DynamicRoadmap& rb = *b.roadmap;
  const int oa = ra.AddObstacle();
  const int ob = rb.AddObstacle();
  const Aabb bounds = sc.map.bounds();
  const Vec3 mid = 0.5 * (bounds.lo + bounds.hi);
  std::size_t decomposed = 0;
  for (int event = 0; event < 24; ++event) {
    const Obb pose = Obb::FromYaw(Vec3(bounds.lo.x() + 1.0 + 0.08 * event, mid.y(), mid.z()), 0.3,
                                  Vec3(0.3, 0.3, 0.9));
    ra.Restore(oa);
    rb.Restore(ob);
    decomposed += ra.Place(oa, pose);
    rb.Place(ob, pose);
    ra.UpdateGraph();
    rb.UpdateGraph();
    EXPECT_TRUE(SameLeaves(ra, rb)) << "event " << event;
    const GraphDiff d = CompareGraphs(rb.graph(), ra.graph(), 1e-9, &ra.hierarchy());
    EXPECT_TRUE(d.empty()) << "event " << event << ": missing " << d.missing_edges << " extra "
                           << d.extra_edges << " doors " << d.door_mismatches;
    if (event % 6 == 5) EXPECT_TRUE(CompareWithRebuilt(ra).empty()) << "event " << event;
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(decomposed, 24U);
  return {ra.doors().counters(), rb.doors().counters()};
}

TEST(Switches, WarmDoorLpsOnACreepingBoxChangeNoEdge) {
  // Without the certificate, which would answer most warm pairs before their LP.
  const auto c = CreepingBox("warm_door_lps", "warm_door_certificate");
  EXPECT_EQ(c[1].warm_tried, 0U);
  EXPECT_GT(c[0].warm_tried, c[0].lp_calls / 2) << "the creeping box should give most LPs a guess";
  EXPECT_GT(c[0].warm_hits, c[0].warm_tried / 2);
}

TEST(Switches, WarmDoorCertificateOnACreepingBoxChangesNoEdgeAndSavesMostLps) {
  const auto c = CreepingBox("warm_door_certificate");
  EXPECT_EQ(c[1].warm_certified, 0U);
  EXPECT_GT(c[0].warm_certified, c[0].lp_calls) << "most warm pairs should need no LP";
  EXPECT_LT(c[0].lp_calls, c[1].lp_calls / 2);
  // The pairs answered are those the LP answered (the same pairs asked: the same edges).
  EXPECT_EQ(c[0].pairs, c[1].pairs);
}

// The leaves and edges of a roadmap named by the leaves' centroids (to 1e-9 m; a multiset:
// pieces of different roots can coincide), not by their ids: an update recycles the ids of removed
// nodes, so two updates per event number the same leaves differently.
struct Canonical {
  std::multiset<std::array<long long, 3>> leaves;
  std::multiset<std::array<long long, 6>> edges;
};
Canonical CanonicalOf(const DynamicRoadmap& r) {
  auto key = [&](NodeId id) {
    const Vec3 c = r.hierarchy()[id].piece.geometry.centroid * 1e9;
    return std::array<long long, 3>{std::llround(c.x()), std::llround(c.y()), std::llround(c.z())};
  };
  Canonical out;
  for (NodeId id : r.hierarchy().Leaves()) {
    out.leaves.insert(key(id));
    for (const GraphEdge& e : r.graph().Neighbors(id)) {
      auto a = key(id), b = key(e.other);
      if (b < a) std::swap(a, b);
      out.edges.insert({a[0], a[1], a[2], b[0], b[1], b[2]});
    }
  }
  return out;
}

TEST(Switches, ThePapersProtocolGivesTheGraphOfTheMergedOne) {
  // The paper updates the graph after the restoration and again after the decomposition;
  // dfsr once after both. The graphs after each event must be the same.
  const datasets::Scenario sc = testing::ReducedCluster();
  auto a = testing::BuildClusterRoadmap(sc);
  auto b = testing::BuildClusterRoadmap(sc);
  DynamicRoadmap& merged = *a.roadmap;
  DynamicRoadmap& per_step = *b.roadmap;
  const Vec3 size = sc.map.bounds().hi - sc.map.bounds().lo;
  Rng rng(5);
  std::vector<int> ids;
  for (int i = 0; i < 3; ++i) {
    ids.push_back(merged.AddObstacle());
    per_step.AddObstacle();
  }
  for (int event = 0; event < 20; ++event) {
    const int o = ids[static_cast<std::size_t>(event) % ids.size()];
    Obb pose = RandomPose(rng, size);
    pose.center += sc.map.bounds().lo;
    merged.Restore(o);
    merged.Place(o, pose);
    merged.UpdateGraph();
    per_step.Restore(o);
    per_step.UpdateGraph();
    per_step.Place(o, pose);
    per_step.UpdateGraph();
    const Canonical cm = CanonicalOf(merged), cp = CanonicalOf(per_step);
    ASSERT_EQ(cm.leaves.size(), merged.hierarchy().Leaves().size());
    ASSERT_EQ(cm.leaves, cp.leaves) << "event " << event;
    ASSERT_EQ(cm.edges, cp.edges) << "event " << event;
    ASSERT_TRUE(CompareWithRebuilt(per_step).empty()) << "event " << event;
  }
  EXPECT_GT(per_step.graph().edge_count(), 100U);
}

TEST(Switches, TableIsConsistent) {
  std::vector<std::string> names, flags;
  for (const SwitchInfo& s : Switches()) {
    EXPECT_TRUE(s.fallback) << s.name << ": on is dfsr's way, the `default` configuration";
    EXPECT_NE(std::string(s.help).find("dfsr's"), std::string::npos) << s.name;
    names.emplace_back(s.name);
    flags.emplace_back(s.flag);
    bench::RunConfig c;
    EXPECT_EQ(s.get(c), s.fallback) << s.name;
    s.set(c, false);
    EXPECT_FALSE(s.get(c)) << s.name;
    s.set(c, true);
    EXPECT_TRUE(s.get(c)) << s.name;
  }
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  EXPECT_EQ(std::set<std::string>(flags.begin(), flags.end()).size(), flags.size());
  EXPECT_EQ(names.front(), "root_graph");
}

TEST(Switches, UnknownNamesAndBadValuesAreClearErrors) {
  EXPECT_TRUE(testing::ThrowsErrorWith([] { bench::SwitchNamed("fast_lp"); },
                                       "unknown switch 'fast_lp'; valid: root_graph"));
  const SwitchInfo& s = bench::SwitchNamed("via_reuse");
  EXPECT_TRUE(bench::ParseSwitchValue(s, "1"));
  EXPECT_FALSE(bench::ParseSwitchValue(s, "false"));
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { bench::ParseSwitchValue(s, "maybe"); },
                                       "switch via_reuse: 'maybe' is not a value"));
  // In a matrix: a switch is a parameter, 0 or 1.
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [] {
        bench::ParseMatrix(
            R"({"name": "x", "scenarios": "cluster", "parameters": {"via_reuse": 2}})");
      },
      "'parameters.via_reuse' must be in [0, 1], got 2"));
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [] {
        bench::ParseMatrix(R"({"name": "x", "scenarios": "cluster",
                               "configs": [{"parameters": {"fast_lp": 0}}]})");
      },
      "'configs[0].parameters.fast_lp' is not a known key"));
}

TEST(Switches, MatrixCellsCarryThemAndKeysChangeOnlyWhenOff) {
  const bench::Matrix m = bench::ParseMatrix(
      R"({"name": "x", "scenarios": "cluster", "configs": [
           {"name": "on"}, {"name": "off", "parameters": {"clip_pieces": 0, "true_obb": 0}}]})");
  ASSERT_EQ(m.cells.size(), 2U);
  EXPECT_TRUE(m.cells[0].Switch("clip_pieces"));
  EXPECT_EQ(m.cells[0].json.find("clip_pieces"), std::string::npos);
  EXPECT_FALSE(m.cells[1].Switch("clip_pieces"));
  EXPECT_FALSE(m.cells[1].ToRunConfig().roadmap.clip_pieces);
  EXPECT_FALSE(m.cells[1].ToRunConfig().true_obb);
  EXPECT_NE(m.cells[1].json.find("\"clip_pieces\":0"), std::string::npos);
}

TEST(Switches, NamedConfigurationsSetThem) {
  const bench::RunConfig faithful = bench::NamedConfig("faithful");
  const bench::RunConfig def = bench::NamedConfig("default");
  const bench::RunConfig paper = bench::NamedConfig("paper");
  for (const SwitchInfo& s : Switches()) {
    EXPECT_FALSE(s.get(faithful)) << s.name;
    EXPECT_TRUE(s.get(def)) << s.name;
    // paper: dfsr's kernel with the paper's door per LP and its decomposition of a restored
    // node into new pieces.
    const std::string n = s.name;
    EXPECT_EQ(s.get(paper), n != "root_graph" && n != "keep_unchanged_pieces" &&
                                n != "warm_door_certificate" && n != "transient_aabb_filter")
        << s.name;
  }
  // baseline, the paper-faithful stand-in of the older tables, cuts a restored node anew too.
  EXPECT_FALSE(bench::SwitchNamed("keep_unchanged_pieces").get(bench::NamedConfig("baseline")));
  EXPECT_FALSE(bench::SwitchNamed("warm_door_certificate").get(bench::NamedConfig("baseline")));
  EXPECT_EQ(faithful.variants[variants::Seam::kDoor], "centroid");
  EXPECT_EQ(faithful.variants[variants::Seam::kQuery], "cloud(spacing=0.1)");
}

}  // namespace
}  // namespace dfsr
