// Extension point: how the roadmap asks the stabbing index which roots an obstacle may meet.
// `box` asks once with the inflated box's AABB (exact: every root meeting the box is found);
// the paper asks with points sampled on the obstacle, which can miss a root that enters the
// box between samples - the safety oracle shows what that costs.
#pragma once

#include <string>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/roadmap/stabbing_index.hpp"

namespace dfsr {

class StabbingQuery {
 public:
  virtual ~StabbingQuery() = default;
  StabbingQuery() = default;
  StabbingQuery(const StabbingQuery&) = delete;
  StabbingQuery& operator=(const StabbingQuery&) = delete;

  /// Ids of the roots to test against the inflated box, ascending, each once. Throws
  /// dfsr::Error if the index lacks the capability this query needs (see CheckIndex).
  void Candidates(const StabbingIndex& index, const Obb& inflated, std::vector<int>& out) const;
  /// Throws dfsr::Error naming both specs if `index` cannot answer this query's kind.
  void CheckIndex(const StabbingIndex& index) const;
  /// True if every root meeting the box is returned (the roadmap is then exactly safe).
  virtual bool exact() const = 0;
  virtual std::string spec() const = 0;

 protected:
  virtual bool needs_point_queries() const = 0;
  virtual bool needs_box_queries() const = 0;
  /// Appends candidates (any order, duplicates allowed); the base sorts and dedups.
  virtual void DoCandidates(const StabbingIndex& index, const Obb& inflated,
                            std::vector<int>& out) const = 0;
};

}  // namespace dfsr
