// A* and Dijkstra: one best-first search with and without the Euclidean heuristic.
#pragma once

#include "dfsr/planning/path_search.hpp"

namespace dfsr::planning {

/// Best-first search on f = g + w·h, h the Euclidean distance to the goal's room. w = 1: A*
/// (admissible and consistent for SearchGraph's costs, so optimal with a closed set); w = 0:
/// Dijkstra. Ties are broken by vertex index, so the result is deterministic.
class BestFirstSearch final : public PathSearch {
 public:
  explicit BestFirstSearch(double heuristic_weight) : weight_(heuristic_weight) {}

 protected:
  SearchResult DoSearch(const SearchGraph& g, int start, int goal) const override;

 private:
  double weight_;
};

}  // namespace dfsr::planning
