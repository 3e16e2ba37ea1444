#include "dfsr/roadmap/stabbing_query.hpp"

#include <algorithm>

namespace dfsr {

void StabbingQuery::Candidates(const StabbingIndex& index, const Obb& inflated,
                               std::vector<int>& out) const {
  out.clear();
  DoCandidates(index, inflated, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace dfsr
