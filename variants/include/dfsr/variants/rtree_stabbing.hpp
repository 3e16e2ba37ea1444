// Stabbing index "rtree": a Boost.Geometry R*-tree over the boxes, bulk-loaded (packed) in
// Build. Boost's `intersects` is closed (touching counts); every candidate is re-tested
// exactly with Aabb::Contains / Overlaps anyway.
#pragma once

#include <memory>
#include <vector>

#include "dfsr/roadmap/stabbing_index.hpp"

namespace dfsr::variants {

class RtreeStabbing final : public StabbingIndex {
 public:
  /// `max_elements`: R*-tree node capacity (entries per node).
  explicit RtreeStabbing(int max_elements = 16);
  ~RtreeStabbing() override;

 protected:
  void DoBuild(std::span<const Aabb> boxes) override;
  void DoQueryPoint(const Vec3& p, std::vector<int>& out) const override;
  void DoQueryBox(const Aabb& q, std::vector<int>& out) const override;

 private:
  struct Tree;  // Keeps Boost.Geometry out of this header.
  int max_elements_;
  std::vector<Aabb> boxes_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace dfsr::variants
