// Stabbing index "embree_bvh": an Embree 3 BVH over user geometry of boxes, built once in
// Build. Embree works in single precision: each box's bounds are padded by
// kRelativePad * |coordinate| + kAbsolutePad before rounding to float, so no box is missed, and
// every candidate is re-tested exactly in double precision (Aabb::Contains / Overlaps).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dfsr/roadmap/stabbing_index.hpp"

namespace dfsr::variants {

class EmbreeStabbing final : public StabbingIndex {
 public:
  enum class Quality { kLow, kMedium, kHigh };
  static constexpr double kRelativePad = 1e-6;  ///< Of |coordinate|; float's epsilon is 6e-8.
  static constexpr double kAbsolutePad = 1e-6;  ///< m; covers coordinates near zero.

  explicit EmbreeStabbing(Quality quality = Quality::kHigh);
  ~EmbreeStabbing() override;

  static Quality ParseQuality(const std::string& name);

 protected:
  void DoBuild(std::span<const Aabb> boxes) override;
  /// rtcPointQuery with radius 0 at p.
  void DoQueryPoint(const Vec3& p, std::vector<int>& out) const override;
  /// rtcPointQuery with the sphere around q's centre through its corners (padded).
  void DoQueryBox(const Aabb& q, std::vector<int>& out) const override;

 private:
  struct Embree;  // Device and scene; keeps Embree's headers out of this one.
  Quality quality_;
  std::vector<Aabb> boxes_;
  std::unique_ptr<Embree> embree_;
};

}  // namespace dfsr::variants
