#include "dfsr/bench/named_configs.hpp"

#include <utility>

#include "dfsr/bench/switches.hpp"
#include "dfsr/variants/capabilities.hpp"

namespace dfsr::bench {

namespace {

using variants::Seam;

struct Named {
  const char* name;
  /// (seam, spec) for every seam; the rest of the table's order is free.
  std::vector<std::pair<Seam, const char*>> specs;
  /// The switches (bench/switches.hpp) this configuration turns off; the rest stay on.
  std::vector<std::string> off;
};

// Every switch off: none of dfsr's shortcuts.
std::vector<std::string> AllSwitches() {
  std::vector<std::string> out;
  for (const SwitchInfo& s : Switches()) out.emplace_back(s.name);
  return out;
}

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
       /*off=*/{}},
      {"paper",
       {{Seam::kSeedGenerator, "iris"},
        {Seam::kRedundancy, "vertex"},
        {Seam::kStabbing, "segment_tree"},
        {Seam::kGraphUpdate, "prior(reuse_doors=false)"},
        {Seam::kQuery, "points"},
        {Seam::kDoor, "chebyshev"}},
       /*off=*/
       {"root_graph", "keep_unchanged_pieces", "warm_door_certificate", "transient_aabb_filter"}},
      {"baseline",
       {{Seam::kSeedGenerator, "rils"},
        {Seam::kRedundancy, "vertex"},
        {Seam::kStabbing, "brute"},
        {Seam::kGraphUpdate, "local"},
        {Seam::kQuery, "points"},
        {Seam::kDoor, "chebyshev"}},
       /*off=*/
       {"root_graph", "keep_unchanged_pieces", "warm_door_certificate"}},
      // faithful: the paper implemented plainly, as written (quotes from Guo et al.), on
      // dfsr's kernel with every shortcut switched off (bench/switches.hpp).
      {"faithful",
       {// "we use Iterative Regional Inflation by Semidefinite (IRIS) [...] to extract all free
        // spaces in the map to generate polyhedra".
        {Seam::kSeedGenerator, "iris"},
        // "redundant polyhedra in decomposition procedure will be abandoned" (Fig.: "redundant
        // since it insides" another). The paper names no method; the vertex test (a inside b
        // iff every vertex of a is in b) is the plain one from the pieces' vertices.
        {Seam::kRedundancy, "vertex"},
        // "axis-aligned bounding box of these polyhedra are constructed, and managed by a
        // multi-level segment tree SegTree which is used for efficient stabbing queries".
        {Seam::kStabbing, "segment_tree"},
        // "we take full advantage of the prior information between the convex hulls to avoid
        // unnecessary connectivity checks" (siblings on opposite faces "are naturally
        // disjoint"; the parent's neighbours); every door by its own check: no door reuse.
        // skip_opposite (on) is the paper's: its C1..C4 are pieces of one polyhedron, so only
        // siblings are skipped; dfsr's extension to pieces of other parents is the switch
        // opposite_any_parent, off here as every switch.
        {Seam::kGraphUpdate, "prior(reuse_doors=false)"},
        // "the first thing is to distinguish point clouds which are inside the polyhedra": the
        // segment tree asked with the obstacle's points (its surface, as a sensor sees it).
        {Seam::kQuery, "cloud"},
        // "the geometric center of the intersection between polyhedra as doors".
        {Seam::kDoor, "centroid"}},
       // "The graph will be updated after every polyhedron decomposition and restoration"
       // (merged_updates off); "we build oriented bounding boxing [...] for every moving
       // obstacle" (true_obb off: the box fitted to the obstacle's cloud); the kernel
       // shortcuts are dfsr's, none stated by the paper: all off.
       AllSwitches()},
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
  for (const Named& n : Table()) {
    if (name != n.name) continue;
    for (const std::string& off : n.off) SwitchNamed(off).set(c, false);
  }
  return c;
}

bool ExpectsExactSafety(const RunConfig& cfg) {
  return variants::CapabilitiesOf(Seam::kQuery, cfg.variants[Seam::kQuery])
      .Provides(variants::Capability::kExactQuery);
}

}  // namespace dfsr::bench
