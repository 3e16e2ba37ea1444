// The roadmap file model: built from a roadmap, checked after reading, written and read by
// extension and magic.
#include "dfsr/datasets/roadmap_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "roadmap_file_internal.hpp"

namespace dfsr::datasets {
namespace internal {

void FailRoadmap(const std::string& path, const std::string& problem) {
  throw Error("roadmap file '" + path + "': " + problem);
}

void ValidateRoadmapFile(const std::string& path, const RoadmapFile& file) {
  const RoadmapMapInfo& m = file.map;
  if (!std::isfinite(m.resolution) || m.resolution <= 0.0)
    FailRoadmap(path, "map resolution must be finite and > 0");
  if (!std::isfinite(m.robot_radius) || m.robot_radius < 0.0)
    FailRoadmap(path, "robot radius must be finite and >= 0");
  for (int a = 0; a < 3; ++a) {
    if (m.dims[a] < 1) FailRoadmap(path, "map dims must be at least 1 each");
    if (!std::isfinite(m.origin[a])) FailRoadmap(path, "map origin must be finite");
    if (!std::isfinite(m.world_offset[a])) FailRoadmap(path, "map world_offset must be finite");
  }
  // JSON has no NaN: a non-finite statistic in a binary file could not be written as JSON.
  for (const auto& [key, value] : file.statistics)
    if (!std::isfinite(value)) FailRoadmap(path, "statistic '" + key + "' is not finite");
  std::set<std::int32_t> ids;
  for (const RoadmapFileNode& n : file.nodes) {
    if (n.id < 0) FailRoadmap(path, "node id " + std::to_string(n.id) + " is negative");
    if (!ids.empty() && n.id <= *ids.rbegin())
      FailRoadmap(path, "node ids are not ascending at node " + std::to_string(n.id));
    ids.insert(n.id);
    if (n.rows.empty()) FailRoadmap(path, "node " + std::to_string(n.id) + " has no rows");
    for (const HRow& r : n.rows)
      for (const double v : r)
        if (!std::isfinite(v))
          FailRoadmap(path, "node " + std::to_string(n.id) + " has a non-finite row entry");
  }
  std::set<std::int32_t> leaves;
  for (const RoadmapFileNode& n : file.nodes) {
    const std::string who = "node " + std::to_string(n.id);
    if (n.parent != -1 && ids.count(n.parent) == 0)
      FailRoadmap(path, who + ": parent " + std::to_string(n.parent) + " is not a node");
    if (ids.count(n.root) == 0)
      FailRoadmap(path, who + ": root " + std::to_string(n.root) + " is not a node");
    if (n.parent == -1 && n.root != n.id) FailRoadmap(path, who + " is a root but not its own");
    if (n.leaf) leaves.insert(n.id);
  }
  for (std::size_t i = 0; i < file.edges.size(); ++i) {
    const RoadmapFileEdge& e = file.edges[i];
    const std::string who = "edge " + std::to_string(e.a) + "-" + std::to_string(e.b);
    if (e.a >= e.b) FailRoadmap(path, who + ": ends must be ascending (a < b)");
    if (leaves.count(e.a) == 0 || leaves.count(e.b) == 0)
      FailRoadmap(path, who + ": an end is not a leaf node");
    if (i > 0 && std::pair(file.edges[i - 1].a, file.edges[i - 1].b) >= std::pair(e.a, e.b))
      FailRoadmap(path, who + ": edges are not in ascending order");
    for (const double v : e.door)
      if (!std::isfinite(v)) FailRoadmap(path, who + ": door is not finite");
    if (!std::isfinite(e.width) || e.width < 0.0 || !std::isfinite(e.cost) || e.cost < 0.0)
      FailRoadmap(path, who + ": width and cost must be finite and >= 0");
  }
}

}  // namespace internal

std::vector<std::int32_t> RoadmapFile::Leaves() const {
  std::vector<std::int32_t> out;
  for (const RoadmapFileNode& n : nodes)
    if (n.leaf) out.push_back(n.id);
  return out;
}

RoadmapMapInfo MapInfoOf(const OccupancyGrid& grid, const std::string& source,
                         double robot_radius) {
  RoadmapMapInfo m;
  m.source = source;
  m.resolution = grid.resolution();
  for (int a = 0; a < 3; ++a) {
    m.dims[a] = grid.dims()[a];
    m.origin[a] = grid.origin()[a];
  }
  m.robot_radius = robot_radius;
  m.checksum = grid.Checksum();
  return m;
}

RoadmapFile RoadmapFileOf(const DynamicRoadmap& roadmap, RoadmapMapInfo map,
                          std::map<std::string, std::string> variants) {
  RoadmapFile f;
  f.map = std::move(map);
  f.variants = std::move(variants);
  const Hierarchy& h = roadmap.hierarchy();
  for (std::size_t i = 0; i < h.capacity(); ++i) {
    const auto id = static_cast<NodeId>(i);
    const Node& node = h[id];
    if (!node.alive) continue;
    RoadmapFileNode n;
    n.id = id;
    n.parent = node.parent;
    n.root = node.root;
    n.leaf = node.state == NodeState::kComplete;
    for (const Halfspace& r : node.piece.poly.rows())
      n.rows.push_back({r.n.x(), r.n.y(), r.n.z(), -r.d});
    f.nodes.push_back(std::move(n));
  }
  const NavigationGraph& g = roadmap.graph();
  for (const NodeId v : g.Vertices()) {
    for (const GraphEdge& e : g.Neighbors(v)) {
      if (e.other <= v || e.candidate()) continue;
      f.edges.push_back({v, e.other, {e.door.x(), e.door.y(), e.door.z()}, e.width, e.cost});
    }
  }
  std::sort(f.edges.begin(), f.edges.end(), [](const RoadmapFileEdge& x, const RoadmapFileEdge& y) {
    return std::pair(x.a, x.b) < std::pair(y.a, y.b);
  });
  return f;
}

Polytope PolytopeOf(const RoadmapFileNode& node) {
  Polytope p;
  p.Reserve(node.rows.size());
  for (const HRow& r : node.rows) p.AddUnitRow({Vec3(r[0], r[1], r[2]), -r[3]});
  return p;
}

void WriteRoadmapFile(const std::string& path, const RoadmapFile& file) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") {
    WriteRoadmapJson(path, file);
  } else if (ext == ".dfsrmap" || ext == ".bin") {
    WriteRoadmapBinary(path, file);
  } else {
    internal::FailRoadmap(path, "unknown roadmap extension '" + ext +
                                    "'; use .json (JSON) or .dfsrmap / .bin (binary)");
  }
}

RoadmapFile ReadRoadmapFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) internal::FailRoadmap(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  if (bytes.empty()) internal::FailRoadmap(path, "the file is empty");
  RoadmapFile f;
  if (bytes.compare(0, 7, internal::kRoadmapMagic, 7) == 0) {
    f = internal::ParseRoadmapBinary(path, bytes);
  } else {
    const auto first = bytes.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || bytes[first] != '{') {
      internal::FailRoadmap(path, "neither a binary roadmap (magic DFSRMAP) nor a JSON object");
    }
    f = internal::ParseRoadmapJson(path, bytes);
  }
  internal::ValidateRoadmapFile(path, f);
  return f;
}

}  // namespace dfsr::datasets
