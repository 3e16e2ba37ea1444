// Door points: `chebyshev` (the centre of the largest ball of the intersection: the paper's
// door, the most clearance) and `centroid` (the intersection's centroid: a door in the middle
// of the opening, at the price of a vertex enumeration per edge).
#pragma once

#include "dfsr/roadmap/door_point.hpp"

namespace dfsr::variants {

class ChebyshevDoor final : public DoorPoint {
 protected:
  Vec3 DoCompute(const Piece&, const Piece&, const ChebyshevBall& ball) const override {
    return ball.center;
  }
};

class CentroidDoor final : public DoorPoint {
 protected:
  Vec3 DoCompute(const Piece& a, const Piece& b, const ChebyshevBall& ball) const override;
};

}  // namespace dfsr::variants
