#include "dfsr/bench/named_configs.hpp"

#include "dfsr/variants/registry.hpp"

namespace dfsr::bench {

namespace {

struct Named {
  const char* name;
  const char* seed_generator;
  const char* redundancy;
  const char* stabbing;
  const char* query;
  const char* graph_update;
  const char* door;
};

// default: rils. iris roots make cluster and sparse events cheaper, but on the full real scan
// the graph oracle still finds door mismatches with them (an open LP accuracy issue, see
// docs/DESIGN.md, Configurations), and `default` must pass every check.
constexpr Named kNamed[] = {
    {"default", "rils", "vertex", "embree_bvh", "box", "prior", "chebyshev"},
    {"paper", "iris", "vertex", "segment_tree", "points", "prior(reuse_doors=false)",
     "chebyshev(root_graph=false)"},
    {"baseline", "rils", "vertex", "brute", "points", "local", "chebyshev(root_graph=false)"},
};

}  // namespace

std::vector<std::string> NamedConfigNames() {
  std::vector<std::string> out;
  for (const Named& n : kNamed) out.emplace_back(n.name);
  return out;
}

RunConfig NamedConfig(const std::string& name) {
  for (const Named& n : kNamed) {
    if (name != n.name) continue;
    RunConfig c;
    c.config = name;
    c.seed_generator = n.seed_generator;
    c.redundancy = n.redundancy;
    c.stabbing = n.stabbing;
    c.query = n.query;
    c.graph_update = n.graph_update;
    c.door = n.door;
    return c;
  }
  std::string valid;
  for (const auto& n : NamedConfigNames()) valid += " " + n;
  throw Error("unknown configuration '" + name + "'; valid:" + valid);
}

bool ExpectsExactSafety(const RunConfig& cfg) {
  variants::RegisterBuiltinVariants();
  return variants::StabbingQueries().Create(cfg.query)->exact();
}

}  // namespace dfsr::bench
