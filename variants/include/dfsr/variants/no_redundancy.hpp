// Redundancy check "none": never reports containment, so every good piece is kept. The
// baseline that shows what a real check buys (fewer pieces, a smaller graph).
#pragma once

#include "dfsr/roadmap/redundancy_check.hpp"

namespace dfsr::variants {

/// Not exact (registered without Capability::kExactContainment): Contains is false even when a ⊆ b.
/// It never claims a false containment, so the roadmap stays correct; it only keeps nested pieces.
class NoRedundancy final : public RedundancyCheck {
 public:
  NoRedundancy() : RedundancyCheck(0.0) {}

 protected:
  bool DoContains(const Piece& a, const Piece& b) const override;
};

}  // namespace dfsr::variants
