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
  bool root_graph;  ///< RoadmapOptions::doors.root_graph.
};

// default: the fastest combination that passes every check, chosen by measurement (sum of
// the three scenarios' mean ticks; docs/DESIGN.md, Configurations). iris roots are fewer and
// larger than rils roots, so events touch fewer leaves.
constexpr Named kNamed[] = {
    {"default", "iris", "vertex", "embree_bvh", "box", "prior", "chebyshev", true},
    // Every door by its own LP (no root-graph shortcut): the paper's way.
    {"paper", "iris", "vertex", "segment_tree", "points", "prior(reuse_doors=false)", "chebyshev",
     false},
    {"baseline", "rils", "vertex", "brute", "points", "local", "chebyshev", false},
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
    c.roadmap.doors.root_graph = n.root_graph;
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
