// The colours of dfsr's pictures, meshes and viewer: one per polytope state and one per layer,
// so that a PLY file, a PNG figure and the HTML viewer colour alike (and tests can look for
// them).
#pragma once

#include <cstdint>

#include "dfsr/viz/scene.hpp"

namespace dfsr::viz {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

namespace palette {
inline constexpr Rgb kComplete{66, 133, 244};     ///< Blue: intact free space.
inline constexpr Rgb kDecomposed{251, 188, 5};    ///< Amber: a polytope an obstacle hit.
inline constexpr Rgb kPiece{52, 168, 83};         ///< Green: the pieces that replace it.
inline constexpr Rgb kObstacle{234, 67, 53};      ///< Red: dynamic obstacles.
inline constexpr Rgb kGraph{32, 32, 32};          ///< Near black: graph edges.
inline constexpr Rgb kMap{150, 150, 150};         ///< Grey: occupied voxels.
inline constexpr Rgb kBackground{255, 255, 255};  ///< White.
// Flights (corridor_figure.hpp).
inline constexpr Rgb kTrajectory{142, 36, 170};  ///< Purple: a planned trajectory.
inline constexpr Rgb kDoor{255, 112, 0};         ///< Orange: the door polyline.
inline constexpr Rgb kTrack{0, 0, 0};            ///< Black: the flown track.
inline constexpr Rgb kStart{0, 137, 123};        ///< Teal.
inline constexpr Rgb kGoal{216, 27, 96};         ///< Pink.
}  // namespace palette

/// The colour of a polytope state.
Rgb ColourOf(PolytopeState state);

/// The colour as "#rrggbb".
std::string HexOf(Rgb c);

}  // namespace dfsr::viz
