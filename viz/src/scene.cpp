#include "dfsr/viz/scene.hpp"

#include <unordered_map>

namespace dfsr::viz {

const char* StateName(PolytopeState state) {
  switch (state) {
    case PolytopeState::kComplete:
      return "complete";
    case PolytopeState::kDecomposed:
      return "decomposed";
    case PolytopeState::kPiece:
      return "piece";
  }
  return "?";
}

std::size_t Scene::Count(PolytopeState state) const {
  std::size_t n = 0;
  for (const ScenePolytope& p : polytopes) n += p.state == state ? 1 : 0;
  return n;
}

Aabb Scene::Bounds() const {
  Aabb b;
  for (const ScenePolytope& p : polytopes)
    if (!p.geometry.empty()) b.Extend(p.geometry.aabb);
  for (const GraphSegment& s : graph) {
    b.Extend(s.a);
    b.Extend(s.b);
  }
  for (const Obb& o : obstacles) b.Extend(o.Bounds());
  for (const Aabb& v : voxels) b.Extend(v);
  return b;
}

namespace {

PolytopeState StateOf(bool leaf, std::int32_t parent) {
  if (!leaf) return PolytopeState::kDecomposed;
  return parent < 0 ? PolytopeState::kComplete : PolytopeState::kPiece;
}

void AddEdge(Scene& scene, const Vec3& room_a, const Vec3& door, const Vec3& room_b) {
  scene.graph.push_back({room_a, door});
  scene.graph.push_back({door, room_b});
}

}  // namespace

Scene SceneOf(const datasets::RoadmapFile& file) {
  Scene scene;
  std::unordered_map<std::int32_t, std::size_t> index;
  for (const datasets::RoadmapFileNode& n : file.nodes) {
    ScenePolytope p;
    p.id = n.id;
    p.parent = n.parent;
    p.state = StateOf(n.leaf, n.parent);
    p.geometry = ComputeGeometry(datasets::PolytopeOf(n));
    index[n.id] = scene.polytopes.size();
    scene.polytopes.push_back(std::move(p));
  }
  // Rooms are the leaves' centroids, as NavigationGraph::AddVertex places them.
  for (const datasets::RoadmapFileEdge& e : file.edges) {
    const Vec3 door(e.door[0], e.door[1], e.door[2]);
    AddEdge(scene, scene.polytopes[index.at(e.a)].geometry.centroid, door,
            scene.polytopes[index.at(e.b)].geometry.centroid);
  }
  return scene;
}

Scene SceneOf(const DynamicRoadmap& roadmap, std::span<const std::optional<Obb>> obstacles) {
  Scene scene;
  const Hierarchy& h = roadmap.hierarchy();
  for (std::size_t i = 0; i < h.capacity(); ++i) {
    const Node& n = h[static_cast<NodeId>(i)];
    if (!n.alive) continue;
    ScenePolytope p;
    p.id = static_cast<std::int32_t>(i);
    p.parent = n.parent;
    p.state = StateOf(n.state == NodeState::kComplete, n.parent);
    p.geometry = n.piece.geometry;
    scene.polytopes.push_back(std::move(p));
  }
  const NavigationGraph& g = roadmap.graph();
  for (const NavigationGraph::EdgeRecord& e : g.EdgeList())
    AddEdge(scene, g.Room(e.a), e.door, g.Room(e.b));
  for (const std::optional<Obb>& o : obstacles)
    if (o) scene.obstacles.push_back(*o);
  return scene;
}

void AddMapVoxels(Scene& scene, const OccupancyGrid& grid, std::size_t max_voxels) {
  const Index3& d = grid.dims();
  auto occupied = [&](int i, int j, int k) {
    return grid.InBounds(i, j, k) && grid.at(i, j, k) == Cell::kOccupied;
  };
  std::vector<Aabb> shown;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        if (!occupied(i, j, k)) continue;
        if (occupied(i - 1, j, k) && occupied(i + 1, j, k) && occupied(i, j - 1, k) &&
            occupied(i, j + 1, k) && occupied(i, j, k - 1) && occupied(i, j, k + 1))
          continue;
        if (shown.size() == max_voxels)
          throw Error("map has more than " + std::to_string(max_voxels) +
                      " visible occupied voxels: too many to draw (coarsen it with --res)");
        shown.push_back(grid.VoxelBox(i, j, k));
      }
  scene.voxels.insert(scene.voxels.end(), shown.begin(), shown.end());
}

}  // namespace dfsr::viz
