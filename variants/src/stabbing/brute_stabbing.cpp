#include "dfsr/variants/brute_stabbing.hpp"

namespace dfsr::variants {

void BruteStabbing::DoQueryPoint(const Vec3& p, std::vector<int>& out) const {
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    if (boxes_[i].Contains(p)) out.push_back(static_cast<int>(i));
}

void BruteStabbing::DoQueryBox(const Aabb& q, std::vector<int>& out) const {
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    if (boxes_[i].Overlaps(q)) out.push_back(static_cast<int>(i));
}

}  // namespace dfsr::variants
