// The one place where every built-in variant is registered.
#include <mutex>

#include "dfsr/variants/brute_stabbing.hpp"
#include "dfsr/variants/cgal_redundancy.hpp"
#include "dfsr/variants/door_points.hpp"
#include "dfsr/variants/embree_stabbing.hpp"
#include "dfsr/variants/firi.hpp"
#include "dfsr/variants/iris.hpp"
#include "dfsr/variants/local_updater.hpp"
#include "dfsr/variants/lp_redundancy.hpp"
#include "dfsr/variants/no_redundancy.hpp"
#include "dfsr/variants/prior_updater.hpp"
#include "dfsr/variants/rebuild_updater.hpp"
#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/rils.hpp"
#include "dfsr/variants/rtree_stabbing.hpp"
#include "dfsr/variants/segment_tree_stabbing.hpp"
#include "dfsr/variants/stabbing_queries.hpp"
#include "dfsr/variants/vertex_redundancy.hpp"

namespace dfsr::variants {
namespace {

void RegisterAll() {
  // Capability declarations shared by several entries.
  const CapabilitiesFn exact_containment = Declares({{Capability::kExactContainment}, {}});
  const CapabilitiesFn point_and_box_queries =
      Declares({{Capability::kPointQueries, Capability::kBoxQueries}, {}});

  SeedGenerators().Register(
      {"rils",
       "RILS/DecompUtil seed decomposition: nearest obstacle points' tangent planes, then the "
       "local box, then exact repair",
       {ParamDecl::Choice("points", "centres", {"centres", "corners"},
                          "obstacle points per surface voxel: its centre or its 8 corners"),
        ParamDecl::Bool("repair", true,
                        "exact repair against whole voxel cubes (false: raw output, unsafe)")},
       [](const ParamValues& v) -> std::unique_ptr<SeedGenerator> {
         RilsOptions o;
         o.points = ObstaclePointsFromString(v.GetChoice("points"));
         o.repair = v.GetBool("repair");
         return std::make_unique<Rils>(o);
       }});

  SeedGenerators().Register(
      {"iris",
       "IRIS (Deits & Tedrake): ellipsoid from a small sphere at the seed; each round one "
       "separating plane per surface voxel cube (nearest first, least-distance QP), the box, "
       "then the MVIE; until the volume stops growing",
       {ParamDecl::Double("start_radius", 1e-2, 1e-6, 1.0,
                          "radius of the starting sphere at the seed (m)"),
        ParamDecl::Double("volume_tol", 2e-2, 0.0, 1.0,
                          "stop when a round grows the ellipsoid volume by less than this "
                          "fraction"),
        ParamDecl::Int("max_iterations", 100, 1, 10000, "rounds (planes + MVIE) at most"),
        ParamDecl::Bool("require_seed", true,
                        "return the previous region if a round's region loses the seed")},
       [](const ParamValues& v) -> std::unique_ptr<SeedGenerator> {
         IrisOptions o;
         o.start_radius = v.GetDouble("start_radius");
         o.volume_tol = v.GetDouble("volume_tol");
         o.max_iterations = static_cast<int>(v.GetInt("max_iterations"));
         o.require_seed = v.GetBool("require_seed");
         return std::make_unique<Iris>(o);
       }});

  SeedGenerators().Register(
      {"firi",
       "FIRI (Wang et al. T-RO 2025): restrictive inflation in the ellipsoid's frame, greedy "
       "nearest-first selection, warm-started MVIE, repeated; then exact repair",
       {ParamDecl::Choice("points", "centres", {"centres", "corners"},
                          "obstacle points per surface voxel: its centre or its 8 corners"),
        ParamDecl::Choice("mode", "volume", {"volume", "fixed"},
                          "volume: stop on a small ellipsoid-volume gain; fixed: `iterations` "
                          "inflations"),
        ParamDecl::Double("volume_tol", 0.02, 0.0, 10.0,
                          "volume mode: stop when an MVIE gains less than this (relative)"),
        ParamDecl::Int("max_iterations", 10, 1, 1000, "volume mode: cap on inflations (count)"),
        ParamDecl::Int("iterations", 4, 1, 1000,
                       "fixed mode: inflations (count; GCOPTER: 4, with 3 MVIEs)"),
        ParamDecl::Bool("repair", true,
                        "exact repair against whole voxel cubes (false: raw output, unsafe)")},
       [](const ParamValues& v) -> std::unique_ptr<SeedGenerator> {
         FiriOptions o;
         o.points = ObstaclePointsFromString(v.GetChoice("points"));
         o.mode = v.GetChoice("mode") == "fixed" ? FiriOptions::Mode::kFixed
                                                 : FiriOptions::Mode::kVolume;
         o.volume_tol = v.GetDouble("volume_tol");
         o.max_iterations = static_cast<int>(v.GetInt("max_iterations"));
         o.iterations = static_cast<int>(v.GetInt("iterations"));
         o.repair = v.GetBool("repair");
         return std::make_unique<Firi>(o);
       }});

  // [seed variants: add new SeedGenerators().Register(...) calls above this line]

  RedundancyChecks().Register(
      {"vertex",
       "a ⊆ b iff every vertex of a satisfies every row of b (the paper's check)",
       {ParamDecl::Double("tol", 1e-9, 0.0, 1e-3, "containment tolerance (m)")},
       [](const ParamValues& v) -> std::unique_ptr<RedundancyCheck> {
         return std::make_unique<VertexRedundancy>(v.GetDouble("tol"));
       },
       exact_containment});

  RedundancyChecks().Register(
      {"lp",
       "a ⊆ b iff max n·x over a <= d + tol for every row of b (one LP per row; rows shared "
       "with a skipped)",
       {ParamDecl::Double("tol", 1e-9, 0.0, 1e-3, "containment tolerance on each row (m)")},
       [](const ParamValues& v) -> std::unique_ptr<RedundancyCheck> {
         return std::make_unique<LpRedundancy>(v.GetDouble("tol"));
       },
       exact_containment});
  RedundancyChecks().Register(
      {"cgal",
       "exact reference: the LPs of lp solved and compared exactly by CGAL (Gmpzf) on the "
       "double rows",
       {ParamDecl::Double("tol", 0.0, 0.0, 1e-3,
                          "b's offsets relaxed by this, exactly (m); 0 = exact containment")},
       [](const ParamValues& v) -> std::unique_ptr<RedundancyCheck> {
         return std::make_unique<CgalRedundancy>(v.GetDouble("tol"));
       },
       exact_containment});
  RedundancyChecks().Register({"none",
                               "never contained: keeps every good piece (baseline; not exact)",
                               {},
                               [](const ParamValues&) -> std::unique_ptr<RedundancyCheck> {
                                 return std::make_unique<NoRedundancy>();
                               }});

  // [redundancy variants: add new RedundancyChecks().Register(...) calls above this line]

  StabbingIndexes().Register({"brute",
                              "linear scan over the roots' AABBs (the reference)",
                              {},
                              [](const ParamValues&) -> std::unique_ptr<StabbingIndex> {
                                return std::make_unique<BruteStabbing>();
                              },
                              point_and_box_queries});

  StabbingIndexes().Register(
      {"segment_tree",
       "the paper's multi-level segment tree (x, y segment trees; z interval tree): O(n log^2 n) "
       "storage, O(log^3 n + k) point query; box query O(log n + k_x), k_x = boxes in q's x-slab",
       {ParamDecl::Int("leaf", 8, 1, 64,
                       "boxes (count) at or below which a y/z structure is a flat bucket")},
       [](const ParamValues& v) -> std::unique_ptr<StabbingIndex> {
         return std::make_unique<SegmentTreeStabbing>(static_cast<int>(v.GetInt("leaf")));
       },
       point_and_box_queries});
  StabbingIndexes().Register(
      {"rtree",
       "Boost.Geometry R*-tree, bulk-loaded; candidates re-tested exactly",
       {ParamDecl::Int("max_elements", 16, 4, 64, "node capacity (entries per node)")},
       [](const ParamValues& v) -> std::unique_ptr<StabbingIndex> {
         return std::make_unique<RtreeStabbing>(static_cast<int>(v.GetInt("max_elements")));
       },
       point_and_box_queries});
  StabbingIndexes().Register(
      {"embree_bvh",
       "Embree 3 BVH over user-geometry boxes (float, padded), rtcPointQuery for points and "
       "boxes, candidates re-tested exactly in double",
       {ParamDecl::Choice("quality", "high", {"low", "medium", "high"},
                          "Embree BVH build quality (higher: slower build, faster queries)")},
       [](const ParamValues& v) -> std::unique_ptr<StabbingIndex> {
         return std::make_unique<EmbreeStabbing>(
             EmbreeStabbing::ParseQuality(v.GetChoice("quality")));
       },
       point_and_box_queries});

  // [stabbing variants: add new StabbingIndexes().Register(...) calls above this line]

  GraphUpdaters().Register({"rebuild",
                            "the whole graph from scratch after every event (the oracle)",
                            {},
                            [](const ParamValues&) -> std::unique_ptr<GraphUpdater> {
                              return std::make_unique<RebuildUpdater>();
                            }});
  GraphUpdaters().Register(
      {"local",
       "each new leaf against every vertex whose AABB overlaps it (no prior knowledge)",
       {},
       [](const ParamValues&) -> std::unique_ptr<GraphUpdater> {
         return std::make_unique<LocalUpdater>();
       }});
  GraphUpdaters().Register(
      {"prior",
       "the paper's prior knowledge: pieces against the parent's neighbours and siblings; "
       "restored nodes against leaves of adjacent roots",
       {ParamDecl::Bool("skip_opposite", true,
                        "skip sibling pieces cut by opposite faces of one box (disjoint; the "
                        "paper's); pieces of any parents with the opposite_any_parent switch"),
        ParamDecl::Bool("reuse_doors", true,
                        "keep a parent's door whose ball lies in the piece, and the root "
                        "graph's doors between roots (exact; no LP)")},
       [](const ParamValues& v) -> std::unique_ptr<GraphUpdater> {
         return std::make_unique<PriorUpdater>(v.GetBool("skip_opposite"),
                                               v.GetBool("reuse_doors"));
       },
       [](const ParamValues& v) {
         Capabilities c;
         if (v.GetBool("reuse_doors"))
           c.needs.push_back({Seam::kDoor, Capability::kBallCentreDoors,
                              "use --door chebyshev, or prior(reuse_doors=false)",
                              "reuses largest-ball doors"});
         return c;
       }});

  StabbingQueries().Register({"box",
                              "one box query with the inflated box's AABB (exact)",
                              {},
                              [](const ParamValues&) -> std::unique_ptr<StabbingQuery> {
                                return std::make_unique<BoxQuery>();
                              },
                              Declares({{Capability::kExactQuery},
                                        {{Seam::kStabbing, Capability::kBoxQueries,
                                          "use a stabbing index with box queries, or --query "
                                          "points"}}})});
  StabbingQueries().Register(
      {"points",
       "a point query per sample of the inflated box on a solid grid (inexact between "
       "samples)",
       {ParamDecl::Double("spacing", 0.1, 0.01, 10.0,
                          "largest sample distance along a box axis (m)")},
       [](const ParamValues& v) -> std::unique_ptr<StabbingQuery> {
         return std::make_unique<PointQuery>(v.GetDouble("spacing"));
       },
       Declares({{},
                 {{Seam::kStabbing, Capability::kPointQueries,
                   "use a stabbing index with point queries, or --query box"}}})});

  StabbingQueries().Register(
      {"cloud",
       "the paper's mode: a point query per point of a cloud on the inflated box's surface "
       "(what a depth sensor sees; inexact between points and for roots inside the box)",
       {ParamDecl::Double("spacing", 0.1, 0.01, 10.0,
                          "largest point distance along a face's axis (m)")},
       [](const ParamValues& v) -> std::unique_ptr<StabbingQuery> {
         return std::make_unique<CloudQuery>(v.GetDouble("spacing"));
       },
       Declares({{},
                 {{Seam::kStabbing, Capability::kPointQueries,
                   "use a stabbing index with point queries, or --query box"}}})});

  DoorPoints().Register({"chebyshev",
                         "the centre of the intersection's largest ball (dfsr's door: the most "
                         "clearance)",
                         {},
                         [](const ParamValues&) -> std::unique_ptr<DoorPoint> {
                           return std::make_unique<ChebyshevDoor>();
                         },
                         Declares({{Capability::kBallCentreDoors}, {}})});
  DoorPoints().Register({"centroid",
                         "the paper's door: the intersection's volume centroid, its "
                         "geometric centre (one clip per row of the other piece)",
                         {},
                         [](const ParamValues&) -> std::unique_ptr<DoorPoint> {
                           return std::make_unique<CentroidDoor>();
                         }});
}

}  // namespace

void RegisterBuiltinVariants() {
  static std::once_flag once;
  std::call_once(once, RegisterAll);
}

}  // namespace dfsr::variants
