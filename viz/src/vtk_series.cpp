#include "dfsr/viz/vtk_series.hpp"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/viz/mesh.hpp"

namespace dfsr::viz {
namespace {

/// Points and cells of one frame, in VTK's cell order (lines, then polygons).
struct PolyData {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> lines, polys;
  std::vector<int> line_state, line_node, poly_state, poly_node;

  int Point(const Vec3& p) {
    points.push_back(p);
    return static_cast<int>(points.size()) - 1;
  }
  void AddBox(const std::array<Vec3, 8>& corners, int state) {
    static constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    const int base = static_cast<int>(points.size());
    for (const Vec3& c : corners) Point(c);
    for (const auto& q : kQuads) {
      polys.push_back({base + q[0], base + q[1], base + q[2], base + q[3]});
      poly_state.push_back(state);
      poly_node.push_back(-1);
    }
  }
};

PolyData PolyDataOf(const Scene& scene) {
  PolyData d;
  for (const ScenePolytope& p : scene.polytopes) {
    const int base = static_cast<int>(d.points.size());
    for (const Vec3& v : p.geometry.vertices) d.Point(v);
    for (const PolytopeFace& f : p.geometry.faces) {
      std::vector<int> cell;
      for (int v : p.geometry.Loop(f)) cell.push_back(base + v);
      d.polys.push_back(std::move(cell));
      d.poly_state.push_back(static_cast<int>(p.state));
      d.poly_node.push_back(p.id);
    }
  }
  for (const Obb& b : scene.obstacles) d.AddBox(b.Corners(), kVtkObstacle);
  for (const Aabb& v : scene.voxels) d.AddBox(CornersOf(v), kVtkMap);
  for (const GraphSegment& s : scene.graph) {
    const int a = d.Point(s.a);
    const int b = d.Point(s.b);
    d.lines.push_back({a, b});
    d.line_state.push_back(kVtkGraph);
    d.line_node.push_back(-1);
  }
  return d;
}

void WriteCells(std::ostream& out, const char* tag, const std::vector<std::vector<int>>& cells) {
  out << "      <" << tag << ">\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& c : cells) {
    for (int v : c) out << " " << v;
    out << "\n";
  }
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t offset = 0;
  for (const auto& c : cells) out << " " << (offset += c.size());
  out << "\n        </DataArray>\n      </" << tag << ">\n";
}

void WriteIntArray(std::ostream& out, const char* name, const std::vector<int>& a,
                   const std::vector<int>& b) {
  out << "        <DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (int v : a) out << " " << v;
  for (int v : b) out << " " << v;
  out << "\n        </DataArray>\n";
}

}  // namespace

void WriteVtp(const std::string& path, const Scene& scene) {
  const PolyData d = PolyDataOf(scene);
  std::ostringstream out;
  out << std::setprecision(17);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << d.points.size() << "\" NumberOfVerts=\"0\" "
      << "NumberOfLines=\"" << d.lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\""
      << d.polys.size() << "\">\n"
      << "      <Points>\n"
      << "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& p : d.points) out << " " << p.x() << " " << p.y() << " " << p.z() << "\n";
  out << "        </DataArray>\n      </Points>\n";
  WriteCells(out, "Lines", d.lines);
  WriteCells(out, "Polys", d.polys);
  // Cell data follow VTK's cell order: lines before polygons.
  out << "      <CellData Scalars=\"state\">\n";
  WriteIntArray(out, "state", d.line_state, d.poly_state);
  WriteIntArray(out, "node", d.line_node, d.poly_node);
  out << "      </CellData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  WriteFileAtomically(path, out.view());
}

VtkSeriesWriter::VtkSeriesWriter(std::string dir, std::string name)
    : dir_(std::move(dir)), name_(std::move(name)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error("cannot create " + dir_ + ": " + ec.message());
}

void VtkSeriesWriter::Add(const Scene& scene) {
  char file[64];
  std::snprintf(file, sizeof file, "_%06zu.vtp", times_.size());
  const std::string name = name_ + file;
  WriteVtp((std::filesystem::path(dir_) / name).string(), scene);
  files_.push_back(name);
  times_.push_back(scene.time);
  finished_ = false;
}

std::string VtkSeriesWriter::Finish() {
  const std::string path = (std::filesystem::path(dir_) / (name_ + ".pvd")).string();
  std::ostringstream out;
  out << std::setprecision(17) << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (std::size_t i = 0; i < files_.size(); ++i)
    out << "    <DataSet timestep=\"" << times_[i] << "\" group=\"\" part=\"0\" file=\""
        << files_[i] << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  WriteFileAtomically(path, out.view());
  finished_ = true;
  return path;
}

VtkSeriesWriter::~VtkSeriesWriter() {
  if (finished_) return;
  try {
    Finish();
  } catch (const Error&) {
    // A destructor cannot report; Finish() is the call that does.
  }
}

}  // namespace dfsr::viz
