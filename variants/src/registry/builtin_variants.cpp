// The one place where every built-in variant is registered.
#include <mutex>

#include "dfsr/variants/brute_stabbing.hpp"
#include "dfsr/variants/local_updater.hpp"
#include "dfsr/variants/prior_updater.hpp"
#include "dfsr/variants/rebuild_updater.hpp"
#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/rils.hpp"
#include "dfsr/variants/vertex_redundancy.hpp"

namespace dfsr::variants {
namespace {

void RegisterAll() {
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
         o.points = v.GetChoice("points") == "corners" ? RilsOptions::Points::kCorners
                                                       : RilsOptions::Points::kCentres;
         o.repair = v.GetBool("repair");
         return std::make_unique<Rils>(o);
       }});

  RedundancyChecks().Register(
      {"vertex",
       "a ⊆ b iff every vertex of a satisfies every row of b (the paper's check)",
       {ParamDecl::Double("tol", 1e-9, 0.0, 1e-3, "containment tolerance (m)")},
       [](const ParamValues& v) -> std::unique_ptr<RedundancyCheck> {
         return std::make_unique<VertexRedundancy>(v.GetDouble("tol"));
       }});

  // [redundancy variants: add new RedundancyChecks().Register(...) calls above this line]

  StabbingIndexes().Register({"brute",
                              "linear scan over the roots' AABBs (the reference)",
                              {},
                              [](const ParamValues&) -> std::unique_ptr<StabbingIndex> {
                                return std::make_unique<BruteStabbing>();
                              }});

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
                        "skip sibling pairs cut by opposite faces of one box (disjoint)")},
       [](const ParamValues& v) -> std::unique_ptr<GraphUpdater> {
         return std::make_unique<PriorUpdater>(v.GetBool("skip_opposite"));
       }});
}

}  // namespace

void RegisterBuiltinVariants() {
  static std::once_flag once;
  std::call_once(once, RegisterAll);
}

}  // namespace dfsr::variants
