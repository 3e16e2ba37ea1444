// The raw voxel format's reader and writer: the header is checked field by field and against
// the data's length, so a lying header is refused rather than read past.
#include "dfsr/datasets/voxel_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "dfsr/geometry/atomic_file.hpp"

namespace dfsr::datasets {
namespace {

constexpr const char* kMagic = "dfsr-voxels";
constexpr long long kMaxVoxels = 1LL << 32;  // 4 G voxels (bytes): beyond any map dfsr covers.

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw Error("voxel file '" + path + "': " + problem);
}

/// The next header line, split into a key and its fields; fails if the file ends first.
std::istringstream HeaderLine(const std::string& path, std::istream& in, const std::string& key) {
  std::string line;
  if (!std::getline(in, line)) Fail(path, "header ends before '" + key + "' (file truncated?)");
  std::istringstream fields(line);
  std::string got;
  fields >> got;
  if (got != key) Fail(path, "expected header line '" + key + " ...', got '" + line + "'");
  return fields;
}

void RequireEnd(const std::string& path, std::istringstream& fields, const std::string& key) {
  std::string extra;
  if (fields.fail() || (fields >> extra)) Fail(path, "malformed '" + key + "' header line");
}

}  // namespace

void WriteVoxelFile(const std::string& path, const OccupancyGrid& grid) {
  std::ostringstream out;
  out << kMagic << ' ' << kVoxelFileVersion << '\n'
      << std::setprecision(17) << "dims " << grid.dims().x() << ' ' << grid.dims().y() << ' '
      << grid.dims().z() << '\n'
      << "resolution " << grid.resolution() << '\n'
      << "origin " << grid.origin().x() << ' ' << grid.origin().y() << ' ' << grid.origin().z()
      << '\n'
      << "data\n";
  out.write(reinterpret_cast<const char*>(grid.raw().data()),
            static_cast<std::streamsize>(grid.raw().size()));
  WriteFileAtomically(path, out.str());
}

OccupancyGrid ReadVoxelFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buf;
  buf << file.rdbuf();
  const std::string bytes = buf.str();
  if (bytes.empty()) Fail(path, "the file is empty");
  std::istringstream in(bytes);

  std::istringstream magic = HeaderLine(path, in, kMagic);
  int version = 0;
  magic >> version;
  if (magic.fail()) Fail(path, "malformed first line (expected 'dfsr-voxels 1')");
  if (version != kVoxelFileVersion) {
    Fail(path, "version " + std::to_string(version) + " is not supported (this dfsr reads " +
                   std::to_string(kVoxelFileVersion) + ")");
  }
  std::istringstream d = HeaderLine(path, in, "dims");
  long long dx = 0, dy = 0, dz = 0;
  d >> dx >> dy >> dz;
  RequireEnd(path, d, "dims");
  if (dx < 1 || dy < 1 || dz < 1) Fail(path, "dims must be at least 1 each");
  if (dx > kMaxVoxels || dy > kMaxVoxels || dz > kMaxVoxels || dx > kMaxVoxels / dy ||
      dx * dy > kMaxVoxels / dz)
    Fail(path, "dims are too large");
  std::istringstream r = HeaderLine(path, in, "resolution");
  double res = 0.0;
  r >> res;
  RequireEnd(path, r, "resolution");
  if (!std::isfinite(res) || res <= 0.0) Fail(path, "resolution must be finite and > 0");
  std::istringstream o = HeaderLine(path, in, "origin");
  Vec3 origin;
  o >> origin.x() >> origin.y() >> origin.z();
  RequireEnd(path, o, "origin");
  if (!AllFinite(origin)) Fail(path, "origin must be finite");
  std::istringstream data = HeaderLine(path, in, "data");
  RequireEnd(path, data, "data");

  // At the end of the stream (no newline after 'data') tellg() is -1, not an offset.
  if (in.eof()) Fail(path, "header's 'data' line does not end with a newline (file truncated?)");
  const auto offset = static_cast<std::size_t>(in.tellg());
  const auto voxels = static_cast<std::size_t>(dx * dy * dz);
  const std::size_t have = bytes.size() - offset;
  if (have < voxels) {
    Fail(path, "data truncated: the header's dims " + std::to_string(dx) + "x" +
                   std::to_string(dy) + "x" + std::to_string(dz) + " need " +
                   std::to_string(voxels) + " bytes, the file holds " + std::to_string(have));
  }
  if (have > voxels) {
    Fail(path, std::to_string(have - voxels) + " bytes after the " + std::to_string(voxels) +
                   " voxels the header's dims announce");
  }
  OccupancyGrid grid(Index3(static_cast<int>(dx), static_cast<int>(dy), static_cast<int>(dz)),
                     origin, res);
  for (std::size_t i = 0; i < voxels; ++i) {
    const auto c = static_cast<unsigned char>(bytes[offset + i]);
    if (c > 2) {
      Fail(path, "voxel " + std::to_string(i) + " has value " + std::to_string(c) +
                     " (0 free, 1 occupied, 2 unknown)");
    }
    grid.set(i, static_cast<Cell>(c));
  }
  return grid;
}

}  // namespace dfsr::datasets
