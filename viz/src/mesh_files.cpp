#include "dfsr/viz/mesh_files.hpp"

#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/viz/mesh.hpp"

namespace dfsr::viz {
namespace {

/// The scene's solid parts as one mesh, in the order the files hold them.
TriangleMesh SolidsOf(const Scene& scene, const MeshExportOptions& o) {
  TriangleMesh m;
  if (o.polytopes)
    for (std::size_t i = 0; i < scene.polytopes.size(); ++i)
      m.AddPolytope(scene.polytopes[i].geometry, ColourOf(scene.polytopes[i].state),
                    static_cast<int>(i));
  if (o.obstacles)
    for (const Obb& b : scene.obstacles) m.AddObb(b, palette::kObstacle, -1);
  if (o.voxels)
    for (const Aabb& v : scene.voxels) m.AddAabb(v, palette::kMap, -1);
  return m;
}

template <class T>
void Put(std::ostream& out, T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // x86-64 and arm64 are little-endian, as the header says.
  out.write(b, sizeof(T));
}

void PutRgb(std::ostream& out, Rgb c) {
  Put(out, c.r);
  Put(out, c.g);
  Put(out, c.b);
}

}  // namespace

void WritePly(const std::string& path, const Scene& scene, const MeshExportOptions& options) {
  const TriangleMesh m = SolidsOf(scene, options);
  const std::size_t segments = options.graph ? scene.graph.size() : 0;
  std::ostringstream out(std::ios::out | std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\n"
      << "comment dfsr roadmap export: polytopes coloured by state (complete "
      << HexOf(palette::kComplete) << ", decomposed " << HexOf(palette::kDecomposed) << ", piece "
      << HexOf(palette::kPiece) << "), obstacles " << HexOf(palette::kObstacle) << ", graph edges\n"
      << "element vertex " << m.vertices.size() + 2 * segments << "\n"
      << "property double x\nproperty double y\nproperty double z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element face " << m.triangles.size() << "\n"
      << "property list uchar int vertex_indices\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element edge " << segments << "\n"
      << "property int vertex1\nproperty int vertex2\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "end_header\n";
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    for (int a = 0; a < 3; ++a) Put(out, m.vertices[i][a]);
    PutRgb(out, m.vertex_colours[i]);
  }
  for (std::size_t s = 0; s < segments; ++s)
    for (const Vec3& p : {scene.graph[s].a, scene.graph[s].b}) {
      for (int a = 0; a < 3; ++a) Put(out, p[a]);
      PutRgb(out, palette::kGraph);
    }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    Put(out, std::uint8_t{3});
    for (int k : m.triangles[t]) Put(out, static_cast<std::int32_t>(k));
    PutRgb(out, m.triangle_colours[t]);
  }
  const auto base = static_cast<std::int32_t>(m.vertices.size());
  for (std::size_t s = 0; s < segments; ++s) {
    Put(out, static_cast<std::int32_t>(base + 2 * s));
    Put(out, static_cast<std::int32_t>(base + 2 * s + 1));
    PutRgb(out, palette::kGraph);
  }
  WriteFileAtomically(path, out.view());
}

void WriteObj(const std::string& path, const Scene& scene, const MeshExportOptions& options) {
  const std::filesystem::path mtl_path = std::filesystem::path(path).replace_extension(".mtl");
  std::ostringstream mtl;
  {
    auto material = [&mtl](const char* name, Rgb c, double opacity) {
      mtl << "newmtl " << name << "\nKd " << c.r / 255.0 << " " << c.g / 255.0 << " " << c.b / 255.0
          << "\nKa 0 0 0\nd " << opacity << "\nillum 1\n\n";
    };
    mtl << std::setprecision(4) << "# dfsr roadmap export: one material per polytope state\n";
    for (PolytopeState s :
         {PolytopeState::kComplete, PolytopeState::kDecomposed, PolytopeState::kPiece})
      material(StateName(s), ColourOf(s), s == PolytopeState::kDecomposed ? 0.3 : 1.0);
    material("obstacle", palette::kObstacle, 1.0);
    material("map", palette::kMap, 1.0);
    material("graph", palette::kGraph, 1.0);
  }
  std::ostringstream out;
  out << std::setprecision(17) << "# dfsr roadmap export (docs/FORMATS.md)\nmtllib "
      << mtl_path.filename().string() << "\n";
  std::size_t next = 1;  // OBJ indices are 1-based and global.
  auto solid = [&](const TriangleMesh& m, const std::string& object, const char* material) {
    if (m.triangles.empty()) return;
    out << "o " << object << "\nusemtl " << material << "\n";
    for (const Vec3& v : m.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& t : m.triangles)
      out << "f " << next + t[0] << " " << next + t[1] << " " << next + t[2] << "\n";
    next += m.vertices.size();
  };
  if (options.polytopes)
    for (const ScenePolytope& p : scene.polytopes) {
      TriangleMesh m;
      m.AddPolytope(p.geometry, ColourOf(p.state), 0);
      solid(m, "polytope_" + std::to_string(p.id) + "_" + StateName(p.state), StateName(p.state));
    }
  if (options.obstacles) {
    TriangleMesh m;
    for (const Obb& b : scene.obstacles) m.AddObb(b, palette::kObstacle, -1);
    solid(m, "obstacles", "obstacle");
  }
  if (options.voxels) {
    TriangleMesh m;
    for (const Aabb& v : scene.voxels) m.AddAabb(v, palette::kMap, -1);
    solid(m, "map", "map");
  }
  if (options.graph && !scene.graph.empty()) {
    out << "o graph\nusemtl graph\n";
    for (const GraphSegment& s : scene.graph)
      for (const Vec3& p : {s.a, s.b}) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (std::size_t s = 0; s < scene.graph.size(); ++s)
      out << "l " << next + 2 * s << " " << next + 2 * s + 1 << "\n";
  }
  // The material file first, so that a whole OBJ never names a missing one; if the OBJ then
  // fails, its material file goes too (neither or both are left).
  WriteFileAtomically(mtl_path.string(), mtl.view());
  try {
    WriteFileAtomically(path, out.view());
  } catch (const Error&) {
    std::error_code ignored;
    std::filesystem::remove(mtl_path, ignored);
    throw;
  }
}

bool IsMeshFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".ply" || ext == ".obj";
}

void WriteMeshFile(const std::string& path, const Scene& scene, const MeshExportOptions& options) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".ply") return WritePly(path, scene, options);
  if (ext == ".obj") return WriteObj(path, scene, options);
  throw Error(path + ": unknown mesh format '" + ext + "'; use .ply or .obj");
}

}  // namespace dfsr::viz
