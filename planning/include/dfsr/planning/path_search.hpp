// Extension point: the shortest path between two vertices of a SearchGraph (A*, Dijkstra).
#pragma once

#include <cstddef>
#include <vector>

#include "dfsr/planning/search_graph.hpp"
#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr::planning {

struct SearchResult {
  bool found = false;
  std::vector<int> vertices;  ///< start ... goal (empty if not found).
  double cost = 0.0;          ///< Sum of edge costs (m).
  std::size_t expanded = 0;   ///< Vertices taken off the open list (work counter).
};

/// Contract (tested for every registered variant against Floyd-Warshall on random graphs): the
/// returned path is a shortest path of the graph's edge costs, from start to goal; found is
/// false exactly when no path exists. Deterministic.
class PathSearch : public SeamVariant {
 public:
  virtual ~PathSearch() = default;
  PathSearch() = default;
  PathSearch(const PathSearch&) = delete;
  PathSearch& operator=(const PathSearch&) = delete;

  /// Throws dfsr::Error if start or goal is not a vertex, or a position is not finite.
  SearchResult Search(const SearchGraph& g, int start, int goal) const;

 protected:
  virtual SearchResult DoSearch(const SearchGraph& g, int start, int goal) const = 0;
};

}  // namespace dfsr::planning
