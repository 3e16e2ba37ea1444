// The JSON form of roadmap files. nlohmann-json prints doubles in their shortest round-trip
// form, so a read-back double is bit-identical. The map checksum is a 16-digit hex string
// (JSON readers of other languages lose a 64-bit integer).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/geometry/atomic_file.hpp"
#include "roadmap_file_internal.hpp"

namespace dfsr::datasets {
namespace {

using json = nlohmann::ordered_json;

constexpr const char* kFormat = "dfsr-roadmap";
constexpr const char* kConvention = "h0*x + h1*y + h2*z + h3 <= 0";

std::string Hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

/// The member `key` of object `j`; a missing one is named.
const json& At(const std::string& path, const json& j, const char* key) {
  if (!j.is_object())
    internal::FailRoadmap(path, std::string("expected an object around '") + key + "'");
  const auto it = j.find(key);
  if (it == j.end()) internal::FailRoadmap(path, std::string("missing field '") + key + "'");
  return *it;
}

}  // namespace

void WriteRoadmapJson(const std::string& path, const RoadmapFile& file) {
  json j;
  j["format"] = kFormat;
  j["version"] = file.version;
  const RoadmapMapInfo& m = file.map;
  j["map"] = {{"source", m.source},
              {"frame", m.frame},
              {"resolution", m.resolution},
              {"dims", m.dims},
              {"origin", m.origin},
              {"world_offset", m.world_offset},
              {"robot_radius", m.robot_radius},
              {"checksum", Hex(m.checksum)}};
  j["variants"] = file.variants;
  j["statistics"] = file.statistics;
  j["hrep"] = kConvention;
  json nodes = json::array();
  for (const RoadmapFileNode& n : file.nodes) {
    nodes.push_back(
        {{"id", n.id}, {"parent", n.parent}, {"root", n.root}, {"leaf", n.leaf}, {"rows", n.rows}});
  }
  j["nodes"] = std::move(nodes);
  j["leaves"] = file.Leaves();
  json edges = json::array();
  for (const RoadmapFileEdge& e : file.edges) {
    edges.push_back(
        {{"a", e.a}, {"b", e.b}, {"door", e.door}, {"width", e.width}, {"cost", e.cost}});
  }
  j["edges"] = std::move(edges);
  WriteFileAtomically(path, j.dump(1) + "\n");
}

namespace internal {

RoadmapFile ParseRoadmapJson(const std::string& path, const std::string& bytes) {
  json j;
  try {
    j = json::parse(bytes);
  } catch (const json::exception& e) {
    FailRoadmap(path, std::string("not valid JSON (truncated?): ") + e.what());
  }
  RoadmapFile f;
  try {
    if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
      FailRoadmap(path, std::string("not a roadmap file (no \"format\": \"") + kFormat + "\")");
    f.version = At(path, j, "version").get<int>();
    if (f.version != kRoadmapFileVersion) {
      FailRoadmap(path, "version " + std::to_string(f.version) +
                            " is not supported (this dfsr reads " +
                            std::to_string(kRoadmapFileVersion) + ")");
    }
    if (At(path, j, "hrep") != kConvention)
      FailRoadmap(path, std::string("rows are not in the convention '") + kConvention + "'");
    const json& m = At(path, j, "map");
    f.map.source = At(path, m, "source").get<std::string>();
    f.map.frame = At(path, m, "frame").get<std::string>();
    f.map.resolution = At(path, m, "resolution").get<double>();
    f.map.dims = At(path, m, "dims").get<std::array<int, 3>>();
    f.map.origin = At(path, m, "origin").get<std::array<double, 3>>();
    f.map.world_offset = At(path, m, "world_offset").get<std::array<double, 3>>();
    f.map.robot_radius = At(path, m, "robot_radius").get<double>();
    const std::string hex = At(path, m, "checksum").get<std::string>();
    std::size_t used = 0;
    try {
      f.map.checksum = std::stoull(hex, &used, 16);
    } catch (const std::exception&) {
      used = 0;
    }
    if (hex.size() != 16 || used != hex.size())
      FailRoadmap(path, "map checksum '" + hex + "' is not 16 hex digits");
    f.variants = At(path, j, "variants").get<std::map<std::string, std::string>>();
    f.statistics = At(path, j, "statistics").get<std::map<std::string, double>>();
    for (const json& n : At(path, j, "nodes")) {
      RoadmapFileNode node;
      node.id = At(path, n, "id").get<std::int32_t>();
      node.parent = At(path, n, "parent").get<std::int32_t>();
      node.root = At(path, n, "root").get<std::int32_t>();
      node.leaf = At(path, n, "leaf").get<bool>();
      node.rows = At(path, n, "rows").get<std::vector<HRow>>();
      f.nodes.push_back(std::move(node));
    }
    for (const json& e : At(path, j, "edges")) {
      f.edges.push_back({At(path, e, "a").get<std::int32_t>(), At(path, e, "b").get<std::int32_t>(),
                         At(path, e, "door").get<std::array<double, 3>>(),
                         At(path, e, "width").get<double>(), At(path, e, "cost").get<double>()});
    }
    if (At(path, j, "leaves").get<std::vector<std::int32_t>>() != f.Leaves())
      FailRoadmap(path, "'leaves' disagrees with the nodes' leaf flags");
  } catch (const json::exception& e) {
    FailRoadmap(path, std::string("a field has the wrong type: ") + e.what());
  }
  return f;
}

}  // namespace internal
}  // namespace dfsr::datasets
