#include "dfsr/roadmap/stabbing_index.hpp"

#include <algorithm>

#include "dfsr/geometry/types.hpp"

namespace dfsr {

void StabbingIndex::Build(std::span<const Aabb> boxes) {
  for (const Aabb& b : boxes)
    if (!b.lo.allFinite() || !b.hi.allFinite() || b.IsEmpty())
      throw Error("StabbingIndex::Build: a box is empty or not finite");
  size_ = boxes.size();
  DoBuild(boxes);
}

void StabbingIndex::QueryPoint(const Vec3& p, std::vector<int>& out) const {
  if (!p.allFinite()) throw Error("StabbingIndex::QueryPoint: point is not finite");
  const std::size_t start = out.size();
  DoQueryPoint(p, out);
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(start), out.end());
}

void StabbingIndex::QueryBox(const Aabb& q, std::vector<int>& out) const {
  if (!q.lo.allFinite() || !q.hi.allFinite() || q.IsEmpty())
    throw Error("StabbingIndex::QueryBox: query box is empty or not finite");
  const std::size_t start = out.size();
  DoQueryBox(q, out);
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(start), out.end());
}

}  // namespace dfsr
