// Open3D's readers, with its console quiet and its failures turned into dfsr::Error. Open3D's
// headers are heavy (about 10 s per translation unit), so they stay in this file.
#include "open3d_reader.hpp"

#include <open3d/geometry/BoundingVolume.h>  // before the geometries that use it (0.16)
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/io/TriangleMeshIO.h>
#include <open3d/utility/Logging.h>

#include <exception>

namespace dfsr::datasets::detail {
namespace {

/// Open3D reports a failed read as `false` plus a console warning; the caller turns `false`
/// into an error with the file's name, so the warning is silenced while reading.
class QuietOpen3D {
 public:
  QuietOpen3D() : level_(open3d::utility::GetVerbosityLevel()) {
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  }
  ~QuietOpen3D() { open3d::utility::SetVerbosityLevel(level_); }
  QuietOpen3D(const QuietOpen3D&) = delete;
  QuietOpen3D& operator=(const QuietOpen3D&) = delete;

 private:
  open3d::utility::VerbosityLevel level_;
};

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw Error("LoadPointCloudMap: '" + path + "': " + problem);
}

}  // namespace

std::vector<Vec3> ReadPointsWithOpen3D(const std::string& path) {
  open3d::geometry::PointCloud cloud;
  bool ok = false;
  try {
    const QuietOpen3D quiet;
    // Keep NaN and infinite points: the caller counts what it skips.
    open3d::io::ReadPointCloudOption option("auto", /*remove_nan_points=*/false,
                                            /*remove_infinite_points=*/false);
    ok = open3d::io::ReadPointCloud(path, cloud, option);
  } catch (const std::exception& e) {
    Fail(path, std::string("Open3D could not read the point cloud: ") + e.what());
  }
  if (!ok)
    Fail(path, "Open3D could not read the point cloud (corrupt, truncated or not this format)");
  return {cloud.points_.begin(), cloud.points_.end()};
}

TriangleMesh ReadMeshWithOpen3D(const std::string& path) {
  open3d::geometry::TriangleMesh mesh;
  bool ok = false;
  try {
    const QuietOpen3D quiet;
    ok = open3d::io::ReadTriangleMesh(path, mesh);
  } catch (const std::exception& e) {
    Fail(path, std::string("Open3D could not read the mesh: ") + e.what());
  }
  if (!ok) Fail(path, "Open3D could not read the mesh (corrupt, truncated or not this format)");
  TriangleMesh out;
  out.vertices.assign(mesh.vertices_.begin(), mesh.vertices_.end());
  out.triangles.reserve(mesh.triangles_.size());
  for (const Eigen::Vector3i& t : mesh.triangles_) out.triangles.push_back({t[0], t[1], t[2]});
  return out;
}

}  // namespace dfsr::datasets::detail
