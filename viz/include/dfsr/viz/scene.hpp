// What a picture, a mesh file or the viewer shows of a roadmap at one moment: its polytopes
// (each with its state in the hierarchy), the navigation graph as line segments, the dynamic
// obstacles and the map's occupied voxels. Every exporter and renderer of dfsr/viz reads this
// one model, so they all show the same thing.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/occupancy_grid.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"

namespace dfsr::viz {

/// A polytope's place in the hierarchy.
enum class PolytopeState : std::uint8_t {
  kComplete = 0,    ///< A root no obstacle meets: Algorithm 1's polytope, intact.
  kDecomposed = 1,  ///< A node an obstacle met: replaced by its children in the free space.
  kPiece = 2,       ///< A complete node below a root: a piece of a decomposition.
};
/// "complete", "decomposed" or "piece" (the files' names of the states).
const char* StateName(PolytopeState state);

struct ScenePolytope {
  std::int32_t id = 0;       ///< Hierarchy node id.
  std::int32_t parent = -1;  ///< -1 for a root.
  PolytopeState state = PolytopeState::kComplete;
  PolytopeGeometry geometry;  ///< Vertices and faces (CCW seen from outside).
};

/// A line segment of the navigation graph: room (leaf centroid) to door.
struct GraphSegment {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
};

struct Scene {
  double time = 0.0;  ///< s since the run started (0 for a static roadmap).
  std::vector<ScenePolytope> polytopes;
  std::vector<GraphSegment> graph;
  std::vector<Obb> obstacles;  ///< As the scenario placed them (not inflated).
  std::vector<Aabb> voxels;    ///< Occupied map voxels (only those with a non-occupied face).

  std::size_t Count(PolytopeState state) const;
  /// Of everything in the scene; empty if the scene is empty.
  Aabb Bounds() const;
};

/// The roadmap file's alive nodes (roots complete, inner nodes decomposed, leaves below a root
/// pieces) and its graph (two segments per edge: room a to door, door to room b).
Scene SceneOf(const datasets::RoadmapFile& file);

/// The roadmap's alive nodes and graph now, with the obstacles as placed (nullopt: not placed).
Scene SceneOf(const DynamicRoadmap& roadmap, std::span<const std::optional<Obb>> obstacles = {});

/// Adds the occupied voxels of `grid` that show (at least one face not against another
/// occupied voxel). A map with more than `max_voxels` of them is refused (dfsr::Error), since
/// every exporter would write them all.
void AddMapVoxels(Scene& scene, const OccupancyGrid& grid, std::size_t max_voxels = 2'000'000);

}  // namespace dfsr::viz
