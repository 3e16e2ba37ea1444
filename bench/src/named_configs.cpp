#include "dfsr/bench/named_configs.hpp"

#include <utility>

#include "dfsr/variants/capabilities.hpp"

namespace dfsr::bench {

namespace {

using variants::Seam;

struct Named {
  const char* name;
  /// (seam, spec) for every seam; the rest of the table's order is free.
  std::vector<std::pair<Seam, const char*>> specs;
  /// RoadmapOptions::doors.root_graph: answer door pairs from the root graph where exact
  /// (beyond the paper; off in the paper's and the baseline's configurations).
  bool root_graph = true;
};

// default: the fastest combination that passes every check, chosen by measurement (sum of
// the three scenarios' mean ticks; docs/DESIGN.md, Configurations). iris roots are fewer and
// larger than rils roots, so events touch fewer leaves.
const std::vector<Named>& Table() {
  static const std::vector<Named> table = {
      {"default",
       {{Seam::kSeedGenerator, "iris"},
        {Seam::kRedundancy, "vertex"},
        {Seam::kStabbing, "embree_bvh"},
        {Seam::kGraphUpdate, "prior"},
        {Seam::kQuery, "box"},
        {Seam::kDoor, "chebyshev"}},
       /*root_graph=*/true},
      {"paper",
       {{Seam::kSeedGenerator, "iris"},
        {Seam::kRedundancy, "vertex"},
        {Seam::kStabbing, "segment_tree"},
        {Seam::kGraphUpdate, "prior(reuse_doors=false)"},
        {Seam::kQuery, "points"},
        {Seam::kDoor, "chebyshev"}},
       /*root_graph=*/false},
      {"baseline",
       {{Seam::kSeedGenerator, "rils"},
        {Seam::kRedundancy, "vertex"},
        {Seam::kStabbing, "brute"},
        {Seam::kGraphUpdate, "local"},
        {Seam::kQuery, "points"},
        {Seam::kDoor, "chebyshev"}},
       /*root_graph=*/false},
  };
  return table;
}

}  // namespace

std::vector<std::string> NamedConfigNames() {
  std::vector<std::string> out;
  for (const Named& n : Table()) out.emplace_back(n.name);
  return out;
}

variants::SeamSpecs NamedVariants(const std::string& name) {
  for (const Named& n : Table()) {
    if (name != n.name) continue;
    variants::SeamSpecs specs;
    for (const auto& [seam, spec] : n.specs) specs.Set(seam, spec);
    if (!specs.complete()) throw Error("named configuration '" + name + "' misses a seam");
    return specs;
  }
  std::string valid;
  for (const auto& n : NamedConfigNames()) valid += " " + n;
  throw Error("unknown configuration '" + name + "'; valid:" + valid);
}

const variants::SeamSpecs& DefaultVariants() {
  static const variants::SeamSpecs specs = NamedVariants("default");
  return specs;
}

RunConfig NamedConfig(const std::string& name) {
  RunConfig c;
  c.config = name;
  c.variants = NamedVariants(name);
  for (const Named& n : Table())
    if (name == n.name) c.roadmap.doors.root_graph = n.root_graph;
  return c;
}

bool ExpectsExactSafety(const RunConfig& cfg) {
  return variants::CapabilitiesOf(Seam::kQuery, cfg.variants[Seam::kQuery])
      .Provides(variants::Capability::kExactQuery);
}

}  // namespace dfsr::bench
