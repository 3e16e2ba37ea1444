#include "dfsr/planning/path_search.hpp"

#include <string>

namespace dfsr::planning {

SearchResult PathSearch::Search(const SearchGraph& g, int start, int goal) const {
  const int n = static_cast<int>(g.size());
  if (start < 0 || start >= n || goal < 0 || goal >= n)
    throw Error("path search '" + spec() + "': start " + std::to_string(start) + " or goal " +
                std::to_string(goal) + " is not a vertex of a graph of " + std::to_string(n));
  if (!g.position[static_cast<std::size_t>(start)].allFinite() ||
      !g.position[static_cast<std::size_t>(goal)].allFinite())
    throw Error("path search '" + spec() + "': start or goal position is not finite");
  SearchResult r = DoSearch(g, start, goal);
  if (r.found && (r.vertices.empty() || r.vertices.front() != start || r.vertices.back() != goal))
    throw Error("path search '" + spec() + "': the variant returned a path that does not join " +
                "start and goal");
  return r;
}

}  // namespace dfsr::planning
