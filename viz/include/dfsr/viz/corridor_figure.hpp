// A flight through its corridor, top-down (x-y): the map's occupied voxels near flight height,
// the corridor polytopes (their shadows, translucent), the planned trajectory, the door
// polyline, the flown track, start, goal, the robot and the obstacles. Panels side by side
// share one camera, so a replan's plan before and after compare in place.
#pragma once

#include <cstdint>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/polytope_geometry.hpp"
#include "dfsr/viz/raster.hpp"

namespace dfsr::viz {

/// Occupied cells of the map projected onto x-y: cell (i, j) covers
/// [x0 + i res, x0 + (i+1) res) x [y0 + j res, y0 + (j+1) res).
struct MapProjection {
  double x0 = 0.0, y0 = 0.0, resolution = 0.1;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> occupied;  ///< nx * ny, row j after row j - 1.
};

struct CorridorPanel {
  std::vector<PolytopeGeometry> corridor;
  Rgb corridor_colour = palette::kComplete;
  std::vector<Vec3> trajectory, doors, track;
  Vec3 start = Vec3::Zero(), goal = Vec3::Zero(), robot = Vec3::Zero();
  std::vector<Obb> obstacles;  ///< True boxes: filled.
  std::vector<Obb> inflated;   ///< As placed in the roadmap: outlined.
};

struct CorridorFigureOptions {
  int panel_width = 720;  ///< Pixels per panel; the height follows the frame's aspect.
  int min_height = 160, max_height = 1080;
  double stack_aspect = 2.5;
  double margin_m = 0.8;         ///< Around what the panels show.
  double corridor_alpha = 0.30;  ///< Opacity of one polytope's shadow.
};

/// The frame every panel shares (x-y bounds of their contents plus the margin; z spans them).
Aabb CorridorFrame(const std::vector<CorridorPanel>& panels, const CorridorFigureOptions& options);

/// Where the panels go: one camera (top-down, orthographic, fitted to CorridorFrame) and size
/// per panel; side by side, or stacked top to bottom when the frame is more than
/// `stack_aspect` times as wide as it is tall (then each panel spans the side-by-side width).
struct CorridorLayout {
  Camera camera;
  int width = 0, height = 0;  ///< One panel.
  bool stacked = false;
  /// The top-left pixel of panel i in the whole picture (panels 2 pixels apart).
  int X(std::size_t i) const { return stacked ? 0 : static_cast<int>(i) * (width + 2); }
  int Y(std::size_t i) const { return stacked ? static_cast<int>(i) * (height + 2) : 0; }
};
CorridorLayout LayoutCorridorPanels(const std::vector<CorridorPanel>& panels,
                                    const CorridorFigureOptions& options);

/// The panels as LayoutCorridorPanels places them, separated by grey lines. Throws dfsr::Error for
/// no panels.
Image RenderCorridorPanels(const std::vector<CorridorPanel>& panels, const MapProjection& map,
                           const CorridorFigureOptions& options = {});

}  // namespace dfsr::viz
