// A scene as mesh files for the viewers people use (MeshLab, Blender, CloudCompare, Open3D,
// ParaView): PLY (binary little-endian, vertex and face colours, the graph as an `edge`
// element) and OBJ (+ an .mtl with one material per state; the graph as `l` lines). Layout in
// docs/FORMATS.md, "Mesh exports".
#pragma once

#include <string>

#include "dfsr/viz/scene.hpp"

namespace dfsr::viz {

/// Which layers of the scene a file holds.
struct MeshExportOptions {
  bool polytopes = true;
  bool graph = true;
  bool obstacles = true;
  bool voxels = false;  ///< Map voxels can be millions of triangles: off unless asked for.
};

/// Writes PLY: the polytopes' boundaries (each polytope its own vertices, in scene order),
/// then obstacle boxes and voxels, then the graph segments' end points; faces are triangles
/// coloured by state (also as vertex colours); the graph is an `edge` element. Throws
/// dfsr::Error if the file cannot be written.
void WritePly(const std::string& path, const Scene& scene, const MeshExportOptions& options = {});

/// Writes OBJ and, beside it, the .mtl it names (same stem): one object per polytope
/// (`o polytope_<id>_<state>`, `usemtl <state>`), then `obstacles`, `map` and `graph` (`l`).
void WriteObj(const std::string& path, const Scene& scene, const MeshExportOptions& options = {});

/// Writes by extension: .ply or .obj; any other is refused.
void WriteMeshFile(const std::string& path, const Scene& scene,
                   const MeshExportOptions& options = {});

/// True if `path` ends in an extension WriteMeshFile writes.
bool IsMeshFile(const std::string& path);

}  // namespace dfsr::viz
