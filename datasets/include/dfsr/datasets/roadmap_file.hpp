// Roadmap files (docs/FORMATS.md, "Roadmap files"): a roadmap's map metadata, the variants it
// was built with, its polytope hierarchy as H-rep rows, its leaves and its graph edges with
// doors; JSON for interchange and a compact little-endian binary form with an FNV-1a checksum.
// Both hold the same model, RoadmapFile, and load back bit-identical doubles.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dfsr/geometry/occupancy_grid.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"

namespace dfsr::datasets {

/// The version the writers write and the readers accept.
inline constexpr int kRoadmapFileVersion = 1;

/// The map a roadmap was built on.
struct RoadmapMapInfo {
  std::string source;              ///< The map file or the built-in scenario it came from.
  std::string frame = "map";       ///< The frame of every coordinate in the file.
  double resolution = 0.0;         ///< m.
  std::array<int, 3> dims{};       ///< Voxels along x, y, z.
  std::array<double, 3> origin{};  ///< The grid's low corner in `frame` (m).
  /// World = frame + this (m): the shift a loader applied to bring a map far from the origin
  /// (a georeferenced cloud) into a local frame; zero for a map read in its own frame.
  std::array<double, 3> world_offset{};
  double robot_radius = 0.0;   ///< The c-space's dilation (m).
  std::uint64_t checksum = 0;  ///< OccupancyGrid::Checksum() of the map before dilation.
  bool operator==(const RoadmapMapInfo&) const = default;
};

/// One H-rep row: h0·x + h1·y + h2·z + h3 <= 0 (dfsr's n·x <= d is h = (n, -d)).
using HRow = std::array<double, 4>;

/// A node of the polytope hierarchy. A static roadmap's nodes are its roots, all leaves.
struct RoadmapFileNode {
  std::int32_t id = 0;
  std::int32_t parent = -1;  ///< -1 for a root.
  std::int32_t root = 0;     ///< The root it descends from (itself for a root).
  bool leaf = true;          ///< A complete node: a polytope of the current free space.
  std::vector<HRow> rows;    ///< Irredundant rows, in the roadmap's order.
  bool operator==(const RoadmapFileNode&) const = default;
};

/// A graph edge between two leaves, a < b.
struct RoadmapFileEdge {
  std::int32_t a = 0;
  std::int32_t b = 0;
  std::array<double, 3> door{};  ///< A point of both leaves (the `door` seam's choice).
  double width = 0.0;            ///< Chebyshev radius of the leaves' intersection (m).
  double cost = 0.0;             ///< |room_a - door| + |door - room_b| (m).
  bool operator==(const RoadmapFileEdge&) const = default;
};

/// A roadmap as files hold it.
struct RoadmapFile {
  int version = kRoadmapFileVersion;
  RoadmapMapInfo map;
  std::map<std::string, std::string> variants;  ///< Seam -> spec (SeamSpecs::ToRecordMap()).
  std::map<std::string, double> statistics;     ///< E.g. coverage, build_s; informative, finite.
  std::vector<RoadmapFileNode> nodes;           ///< Ascending id.
  std::vector<RoadmapFileEdge> edges;           ///< Ascending (a, b).

  /// Ids of the leaf nodes, ascending.
  std::vector<std::int32_t> Leaves() const;
  bool operator==(const RoadmapFile&) const = default;
};

/// The file model of `roadmap`: its alive hierarchy nodes and its graph's edges.
RoadmapFile RoadmapFileOf(const DynamicRoadmap& roadmap, RoadmapMapInfo map,
                          std::map<std::string, std::string> variants);

/// The map info of `grid` as `source`, dilated by `robot_radius`.
RoadmapMapInfo MapInfoOf(const OccupancyGrid& grid, const std::string& source, double robot_radius);

/// The node's rows as a dfsr polytope (n·x <= d).
Polytope PolytopeOf(const RoadmapFileNode& node);

/// Writes JSON (pretty-printed, doubles with round-trip precision).
void WriteRoadmapJson(const std::string& path, const RoadmapFile& file);
/// Writes the binary form.
void WriteRoadmapBinary(const std::string& path, const RoadmapFile& file);
/// Writes by extension: .json is JSON, .dfsrmap or .bin the binary form; any other is refused.
void WriteRoadmapFile(const std::string& path, const RoadmapFile& file);

/// Reads either form (told apart by the binary magic). Throws dfsr::Error naming the file and
/// the problem: cannot open, empty, wrong magic or not JSON, wrong version, truncated, checksum
/// mismatch, a missing or mistyped field, or inconsistent contents (non-finite numbers, a
/// parent, root or edge end that is not a node, an edge end that is not a leaf, leaves that
/// disagree with the nodes).
RoadmapFile ReadRoadmapFile(const std::string& path);

}  // namespace dfsr::datasets
