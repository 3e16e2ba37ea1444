#include "dfsr/planning/search_graph.hpp"

#include <string>

namespace dfsr::planning {

int SearchGraph::AddVertex(const Vec3& p, NodeId id) {
  position.push_back(p);
  edges.emplace_back();
  leaf.push_back(id);
  return static_cast<int>(position.size()) - 1;
}

void SearchGraph::AddEdge(int u, int v, const Vec3& door) {
  const int n = static_cast<int>(size());
  if (u < 0 || v < 0 || u >= n || v >= n || u == v)
    throw Error("SearchGraph::AddEdge: bad edge " + std::to_string(u) + "-" + std::to_string(v) +
                " in a graph of " + std::to_string(n) + " vertices");
  edges[static_cast<std::size_t>(u)].push_back({v, door});
  edges[static_cast<std::size_t>(v)].push_back({u, door});
}

SearchGraph SearchGraph::FromNavigation(const NavigationGraph& g, NodeId start_leaf,
                                        const Vec3& start, NodeId goal_leaf, const Vec3& goal,
                                        std::vector<int>* index_of) {
  SearchGraph out;
  std::vector<int> local;
  std::vector<int>& index = index_of != nullptr ? *index_of : local;
  const std::vector<NodeId> ids = g.Vertices();
  NodeId top = 0;
  for (NodeId id : ids) top = std::max(top, id);
  index.assign(static_cast<std::size_t>(top) + 1, -1);
  out.position.reserve(ids.size());
  for (NodeId id : ids) {
    const Vec3& p = id == goal_leaf ? goal : id == start_leaf ? start : g.Room(id);
    index[static_cast<std::size_t>(id)] = out.AddVertex(p, id);
  }
  for (NodeId id : ids) {
    auto& adj = out.edges[static_cast<std::size_t>(index[static_cast<std::size_t>(id)])];
    for (const GraphEdge& e : g.Neighbors(id))
      if (!e.candidate() && g.HasVertex(e.other))
        adj.push_back({index[static_cast<std::size_t>(e.other)], e.door});
  }
  return out;
}

}  // namespace dfsr::planning
