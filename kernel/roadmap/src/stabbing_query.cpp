#include "dfsr/roadmap/stabbing_query.hpp"

#include <algorithm>

namespace dfsr {

void StabbingQuery::CheckIndex(const StabbingIndex& index) const {
  const StabbingCapabilities c = index.capabilities();
  if (needs_point_queries() && !c.point_queries)
    throw Error("stabbing query '" + spec() + "' needs point queries, which stabbing index '" +
                index.spec() + "' does not answer");
  if (needs_box_queries() && !c.box_queries)
    throw Error("stabbing query '" + spec() + "' needs box queries, which stabbing index '" +
                index.spec() + "' does not answer");
}

void StabbingQuery::Candidates(const StabbingIndex& index, const Obb& inflated,
                               std::vector<int>& out) const {
  out.clear();
  DoCandidates(index, inflated, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace dfsr
