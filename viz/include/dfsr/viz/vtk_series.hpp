// A dynamic run as a VTK time series for ParaView: one XML PolyData file (.vtp, ascii) per
// recorded tick and a .pvd collection that gives each its time. Each frame holds the polytopes
// (one polygon cell per face), the obstacle boxes (six quads each) and the graph (line
// cells), with cell arrays `state` (0 complete, 1 decomposed, 2 piece, 3 obstacle, 4 graph,
// 5 map) and `node` (hierarchy id, -1 for others). Layout in docs/FORMATS.md.
#pragma once

#include <string>
#include <vector>

#include "dfsr/viz/scene.hpp"

namespace dfsr::viz {

/// The `state` cell value of obstacle, graph and map cells (the polytope states are their
/// PolytopeState values).
inline constexpr int kVtkObstacle = 3;
inline constexpr int kVtkGraph = 4;
inline constexpr int kVtkMap = 5;

/// Writes one scene as a .vtp file. Throws dfsr::Error if it cannot be written.
void WriteVtp(const std::string& path, const Scene& scene);

/// Writes the frames of a run into a folder as they come.
class VtkSeriesWriter {
 public:
  /// Creates `dir` (and parents). `name` is the stem of the files: NAME.pvd, NAME_000000.vtp.
  explicit VtkSeriesWriter(std::string dir, std::string name = "run");
  /// Writes the scene as the next frame, at scene.time.
  void Add(const Scene& scene);
  /// Writes NAME.pvd listing every frame so far (also called by the destructor); returns its
  /// path.
  std::string Finish();
  ~VtkSeriesWriter();
  VtkSeriesWriter(const VtkSeriesWriter&) = delete;
  VtkSeriesWriter& operator=(const VtkSeriesWriter&) = delete;

  std::size_t frames() const { return times_.size(); }

 private:
  std::string dir_, name_;
  std::vector<double> times_;
  std::vector<std::string> files_;
  bool finished_ = false;
};

}  // namespace dfsr::viz
