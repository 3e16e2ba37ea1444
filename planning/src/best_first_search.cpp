#include "best_first_search.hpp"

#include <algorithm>
#include <limits>
#include <queue>
#include <tuple>

namespace dfsr::planning {

SearchResult BestFirstSearch::DoSearch(const SearchGraph& g, int start, int goal) const {
  const std::size_t n = g.size();
  const Vec3& target = g.position[static_cast<std::size_t>(goal)];
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  using Item = std::tuple<double, int>;  // (f, vertex): the smallest f, then index, first.
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto h = [&](int v) {
    return weight_ == 0.0 ? 0.0
                          : weight_ * (g.position[static_cast<std::size_t>(v)] - target).norm();
  };
  dist[static_cast<std::size_t>(start)] = 0.0;
  open.emplace(h(start), start);
  SearchResult r;
  while (!open.empty()) {
    const int u = std::get<1>(open.top());
    open.pop();
    const auto su = static_cast<std::size_t>(u);
    if (closed[su]) continue;
    closed[su] = 1;
    ++r.expanded;
    if (u == goal) break;
    const Vec3& pu = g.position[su];
    for (const SearchGraph::Edge& e : g.edges[su]) {
      const auto sv = static_cast<std::size_t>(e.to);
      if (closed[sv]) continue;
      const double d = dist[su] + SearchGraph::Cost(pu, e.door, g.position[sv]);
      if (d < dist[sv]) {
        dist[sv] = d;
        parent[sv] = u;
        open.emplace(d + h(e.to), e.to);
      }
    }
  }
  if (!closed[static_cast<std::size_t>(goal)]) return r;
  r.found = true;
  r.cost = dist[static_cast<std::size_t>(goal)];
  for (int v = goal; v != -1; v = parent[static_cast<std::size_t>(v)]) r.vertices.push_back(v);
  std::reverse(r.vertices.begin(), r.vertices.end());
  return r;
}

}  // namespace dfsr::planning
