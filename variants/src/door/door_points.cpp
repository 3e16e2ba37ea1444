#include "dfsr/variants/door_points.hpp"

namespace dfsr::variants {

Vec3 CentroidDoor::DoCompute(const Piece& a, const Piece& b, const ChebyshevBall& ball) const {
  // The intersection is the clip of a's cached geometry by b's rows.
  Piece both = a;
  for (const Halfspace& h : b.poly.rows()) {
    both = both.Clipped(h);
    if (both.empty()) return ball.center;  // Only a sliver: the ball's centre is inside it.
  }
  return both.geometry.centroid;
}

}  // namespace dfsr::variants
