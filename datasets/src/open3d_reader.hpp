// The one place that includes Open3D: files to plain points and triangles.
#pragma once

#include <string>
#include <vector>

#include "dfsr/datasets/point_cloud_map.hpp"

namespace dfsr::datasets::detail {

/// Every point of a point-cloud file (.pcd, .ply, .xyz, .pts), non-finite ones included so
/// that the caller counts them. Throws dfsr::Error naming the file when Open3D cannot read it.
std::vector<Vec3> ReadPointsWithOpen3D(const std::string& path);

/// The vertices and triangles of a mesh file (.obj, .stl, .off, .ply). Throws dfsr::Error
/// naming the file when Open3D cannot read it.
TriangleMesh ReadMeshWithOpen3D(const std::string& path);

}  // namespace dfsr::datasets::detail
