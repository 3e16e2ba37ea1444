// A self-contained HTML viewer of a roadmap or a dynamic run: one file with three.js inlined
// and the scenes embedded as JSON, so that it opens offline from file://. A person orbits
// (drag), zooms (wheel), toggles layers (polytopes by state, graph, obstacles, map voxels) and
// scrubs time (a slider over the recorded frames). Data layout in docs/FORMATS.md; coordinates
// are rounded to 0.1 mm.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dfsr/viz/scene.hpp"

namespace dfsr::viz {

struct HtmlViewerOptions {
  std::string title = "dfsr roadmap";
  /// three.js's classic build and its OrbitControls (installed from the npm registry by the
  /// build into the build tree: the CMake target dfsr_threejs). Empty: the build's own copy.
  std::string three_js;
  std::string orbit_controls_js;
};

/// The build's three.js copy (empty if the build did not install it).
std::string DefaultThreeJs();
std::string DefaultOrbitControlsJs();

/// The viewer's data, frame by frame, kept compact as it comes (a run's frames are not held as
/// scenes): geometry shared by identical polytopes across frames, per frame its polytopes
/// (geometry, state, node id), graph segments and obstacle boxes; the first frame's map voxels
/// as centres of one size.
class ViewerData {
 public:
  ViewerData();
  ~ViewerData();
  ViewerData(ViewerData&&) noexcept;
  ViewerData& operator=(ViewerData&&) noexcept;
  void Add(const Scene& scene);
  std::size_t frames() const;
  /// The JSON the viewer reads (docs/FORMATS.md, "HTML viewer"). Throws if there is no frame.
  std::string Json(const std::string& title) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Writes the viewer of `data`. Throws dfsr::Error if three.js is missing, there is no frame,
/// or the file cannot be written.
void WriteHtmlViewer(const std::string& path, const ViewerData& data,
                     const HtmlViewerOptions& options = {});
/// The same for a few scenes (a static roadmap is one).
void WriteHtmlViewer(const std::string& path, const std::vector<Scene>& frames,
                     const HtmlViewerOptions& options = {});

}  // namespace dfsr::viz
