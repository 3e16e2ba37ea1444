// Stabbing queries: `box` (one query with the inflated box's AABB: exact), `points` (one point
// query per sample of the inflated box on a solid grid; inexact between samples) and `cloud`
// (the paper's: one point query per point of the box's surface cloud, the points a depth
// sensor sees; inexact between points, and blind to roots wholly inside the box).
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

class CloudQuery final : public StabbingQuery {
 public:
  /// spacing (m): the largest distance between neighbouring points on a face (SurfaceCloud).
  explicit CloudQuery(double spacing);

 protected:
  void DoCandidates(const StabbingIndex& index, const Obb& inflated,
                    std::vector<int>& out) const override;

 private:
  double spacing_;
};

}  // namespace dfsr::variants
