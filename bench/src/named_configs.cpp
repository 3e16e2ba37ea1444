#include "dfsr/bench/named_configs.hpp"

#include "dfsr/variants/registry.hpp"

namespace dfsr::bench {

std::vector<std::string> NamedConfigNames() { return {"default", "paper", "baseline"}; }

RunConfig NamedConfig(const std::string& name) {
  RunConfig c;
  c.config = name;
  if (name == "default") {
    // iris over rils: fewer, larger roots make every event cheaper on cluster and sparse and
    // the sum of the three scenarios' mean ticks 40 % lower (docs/DESIGN.md, Configurations).
    c.seed_generator = "iris";
    c.redundancy = "vertex";
    c.stabbing = "embree_bvh";
    c.query = "box";
    c.graph_update = "prior";
    c.door = "chebyshev";
  } else if (name == "paper") {
    c.seed_generator = "iris";
    c.redundancy = "vertex";
    c.stabbing = "segment_tree";
    c.query = "points";
    c.graph_update = "prior(reuse_doors=false)";
    c.door = "chebyshev(root_graph=false)";
  } else if (name == "baseline") {
    c.seed_generator = "rils";
    c.redundancy = "vertex";
    c.stabbing = "brute";
    c.query = "points";
    c.graph_update = "local";
    c.door = "chebyshev(root_graph=false)";
  } else {
    std::string valid;
    for (const auto& n : NamedConfigNames()) valid += " " + n;
    throw Error("unknown configuration '" + name + "'; valid:" + valid);
  }
  return c;
}

bool ExpectsExactSafety(const RunConfig& cfg) {
  variants::RegisterBuiltinVariants();
  return variants::StabbingQueries().Create(cfg.query)->exact();
}

}  // namespace dfsr::bench
