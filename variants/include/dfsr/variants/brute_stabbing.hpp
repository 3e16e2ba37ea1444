// Stabbing index "brute": a linear scan over all boxes. The reference the others are tested
// against, and fast enough for a few thousand roots.
#pragma once

#include <memory>
#include <vector>

#include "dfsr/roadmap/stabbing_index.hpp"

namespace dfsr::variants {

class BruteStabbing final : public StabbingIndex {
 protected:
  void DoBuild(std::span<const Aabb> boxes) override { boxes_.assign(boxes.begin(), boxes.end()); }
  void DoQueryPoint(const Vec3& p, std::vector<int>& out) const override;
  void DoQueryBox(const Aabb& q, std::vector<int>& out) const override;

 private:
  std::vector<Aabb> boxes_;
};

}  // namespace dfsr::variants
