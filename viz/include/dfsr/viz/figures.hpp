// The figures `dfsr render` draws, after the paper's: the map, the roadmap (a top-down slice and
// a 3-D view), the navigation graph, and one decomposition before and after.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "dfsr/viz/raster.hpp"
#include "dfsr/viz/scene.hpp"

namespace dfsr::viz {

struct FigureOptions {
  int width = 1200;  ///< Pixels (the decomposition figure: both panels together).
  int height = 900;
  /// The 3-D figures' camera (the slice and graph figures always look straight down).
  View view;
  /// Height of the slice (m). NaN: the middle of the polytopes' height. The 3-D roadmap view is
  /// cut away above it (so the corridor's ceiling does not hide the polytopes), the graph
  /// figure shows the map voxels below it.
  double slice_z = std::numeric_limits<double>::quiet_NaN();
  /// Half-thickness of the slab drawn as the slice (m): thin enough to be a section.
  double slice_half_thickness = 1e-3;
  /// Face outlines, in a darker shade of the fill, so neighbouring polytopes stay apart.
  bool outlines = true;
};

/// The figures by name: "map", "slice", "roadmap", "graph", "decomposition".
const std::vector<std::string>& FigureNames();

/// The map's occupied voxels, shaded, coloured by height (the 3-D view).
Image RenderMap(const Scene& scene, const FigureOptions& options = {});
/// A top-down section at slice_z: each polytope's cross-section filled with its state's colour
/// (unshaded, so the colour is exact) and outlined; the map voxels the plane cuts in grey.
Image RenderSlice(const Scene& scene, const FigureOptions& options = {});
/// The polytopes (shaded, coloured by state, outlined) and the map voxels below slice_z.
Image RenderRoadmap(const Scene& scene, const FigureOptions& options = {});
/// Top-down: the map voxels below slice_z in light grey, the graph's edges (room to door to
/// room) as lines, rooms and doors as dots.
Image RenderGraph(const Scene& scene, const FigureOptions& options = {});
/// Two panels side by side, one camera: left, the polytope an obstacle hit (`before`: drawn as
/// complete) with the obstacle; right, its pieces (`after`) with the obstacle. Polytopes are
/// drawn from inside (only their far faces, and every edge), the obstacle over them.
Image RenderDecomposition(const Scene& before, const Scene& after,
                          const FigureOptions& options = {});

/// The slice height `options` asks for, or the middle of the polytopes' height.
double SliceHeight(const Scene& scene, const FigureOptions& options);

}  // namespace dfsr::viz
