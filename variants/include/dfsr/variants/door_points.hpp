// Door points: `chebyshev` (the centre of the largest ball of the intersection: the paper's
// door, the most clearance) and `centroid` (the intersection's centroid: a door in the middle
// of the opening, at the price of a vertex enumeration per edge).
#pragma once

#include "dfsr/roadmap/door_point.hpp"

namespace dfsr::variants {

class ChebyshevDoor final : public DoorPoint {
 public:
  explicit ChebyshevDoor(bool root_graph = true) : root_graph_(root_graph) {}
  bool root_graph() const override { return root_graph_; }

 protected:
  Vec3 DoCompute(const Piece&, const Piece&, const ChebyshevBall& ball) const override {
    return ball.center;
  }

 private:
  bool root_graph_;
};

class CentroidDoor final : public DoorPoint {
 public:
  explicit CentroidDoor(bool root_graph = true) : root_graph_(root_graph) {}
  bool root_graph() const override { return root_graph_; }

 protected:
  Vec3 DoCompute(const Piece& a, const Piece& b, const ChebyshevBall& ball) const override;

 private:
  bool root_graph_;
};

}  // namespace dfsr::variants
