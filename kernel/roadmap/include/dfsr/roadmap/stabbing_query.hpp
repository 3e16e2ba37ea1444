// Extension point: how the roadmap asks the stabbing index which roots an obstacle may meet.
// `box` asks once with the inflated box's AABB (exact: every root meeting the box is found);
// the paper asks with points sampled on the obstacle, which can miss a root that enters the
// box between samples - the safety oracle shows what that costs.
#pragma once

#include <string>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/roadmap/seam_variant.hpp"
#include "dfsr/roadmap/stabbing_index.hpp"

namespace dfsr {

class StabbingQuery : public SeamVariant {
 public:
  virtual ~StabbingQuery() = default;
  StabbingQuery() = default;
  StabbingQuery(const StabbingQuery&) = delete;
  StabbingQuery& operator=(const StabbingQuery&) = delete;

  /// Ids of the roots to test against the inflated box, ascending, each once. The kind of
  /// index query it asks, and whether it is exact (every root meeting the box is returned, so
  /// the roadmap is exactly safe), are declared in its registry entry (variants::Capability).
  void Candidates(const StabbingIndex& index, const Obb& inflated, std::vector<int>& out) const;

 protected:
  /// Appends candidates (any order, duplicates allowed); the base sorts and dedups.
  virtual void DoCandidates(const StabbingIndex& index, const Obb& inflated,
                            std::vector<int>& out) const = 0;
};

}  // namespace dfsr
