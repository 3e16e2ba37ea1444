// Stabbing queries: `box` (one query with the inflated box's AABB: exact) and `points` (the
// paper's mode: one point query per sample of the inflated box on a grid; inexact between
// samples).
#pragma once

#include "dfsr/roadmap/stabbing_query.hpp"

namespace dfsr::variants {

class BoxQuery final : public StabbingQuery {
 protected:
  void DoCandidates(const StabbingIndex& index, const Obb& inflated,
                    std::vector<int>& out) const override;
};

class PointQuery final : public StabbingQuery {
 public:
  /// spacing (m): the largest distance between neighbouring samples along a box axis.
  explicit PointQuery(double spacing);

 protected:
  void DoCandidates(const StabbingIndex& index, const Obb& inflated,
                    std::vector<int>& out) const override;

 private:
  double spacing_;
};

}  // namespace dfsr::variants
