// Extension point: which boxes (the roots' AABBs) contain a point or meet a box.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr {

/// Contract (tested for every registered index against a brute-force scan): QueryPoint returns
/// every box containing p (closed boxes), QueryBox every box meeting q (closed), each id once,
/// in ascending order. Which queries an index answers is declared in its registry entry
/// (variants::Capability), where a combination that needs another is refused before any work.
class StabbingIndex : public SeamVariant {
 public:
  virtual ~StabbingIndex() = default;
  StabbingIndex() = default;
  StabbingIndex(const StabbingIndex&) = delete;
  StabbingIndex& operator=(const StabbingIndex&) = delete;

  void Build(std::span<const Aabb> boxes);
  void QueryPoint(const Vec3& p, std::vector<int>& out) const;
  void QueryBox(const Aabb& q, std::vector<int>& out) const;
  std::size_t size() const { return size_; }

 protected:
  virtual void DoBuild(std::span<const Aabb> boxes) = 0;
  /// Append ids (any order, no duplicates); the base sorts.
  virtual void DoQueryPoint(const Vec3& p, std::vector<int>& out) const = 0;
  virtual void DoQueryBox(const Aabb& q, std::vector<int>& out) const = 0;

 private:
  std::size_t size_ = 0;
};

}  // namespace dfsr
