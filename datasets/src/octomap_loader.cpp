// OctoMap .bt / .ot loader: validate the stream ourselves, parse with liboctomap, re-voxelise.
#include "dfsr/datasets/octomap_loader.hpp"

#include "dfsr/datasets/map_preparation.hpp"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

namespace dfsr::datasets {
namespace {

constexpr const char* kBinaryMagic = "# Octomap OcTree binary file";
constexpr const char* kFullMagic = "# Octomap OcTree file";
constexpr int kTreeDepth = 16;  // liboctomap's fixed depth: leaves live at depth <= 16

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw Error("LoadOctomap: '" + path + "': " + problem);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) Fail(path, "read error");
  return buf.str();
}

struct Header {
  bool full = false;  ///< A full-data tree (.ot): log-odds per node; else binary (.bt).
  std::string id;
  long long size = -1;
  double res = 0.0;
  std::size_t data_offset = 0;
};

Header ParseHeader(const std::string& path, const std::string& bytes) {
  std::istringstream s(bytes);
  std::string line;
  std::getline(s, line);
  Header h;
  if (line.rfind(kFullMagic, 0) == 0) {
    h.full = true;
  } else if (line.rfind(kBinaryMagic, 0) != 0) {
    Fail(path, "not an OctoMap tree (first line is neither '" + std::string(kBinaryMagic) +
                   "' (.bt) nor '" + kFullMagic + "' (.ot))");
  }
  while (std::getline(s, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "data") {
      // The tree starts after this line's newline. A file that ends on the line has no
      // position there (tellg() is -1 at the end of the stream: found by the octomap fuzzer).
      if (s.eof()) Fail(path, "header's 'data' line does not end with a newline (file truncated?)");
      h.data_offset = static_cast<std::size_t>(s.tellg());
      break;
    }
    if (key == "id") {
      fields >> h.id;
    } else if (key == "size") {
      fields >> h.size;
    } else if (key == "res") {
      fields >> h.res;
    } else {
      Fail(path, "unknown header field '" + key + "'");
    }
    if (fields.fail()) Fail(path, "malformed header line '" + line + "'");
  }
  if (h.data_offset == 0) Fail(path, "header has no 'data' line (file truncated?)");
  if (h.id != "OcTree") Fail(path, "tree type '" + h.id + "' is not OcTree");
  if (h.size < 0) Fail(path, "header has no node count ('size')");
  if (!std::isfinite(h.res) || h.res <= 0.0) Fail(path, "header resolution is not positive");
  return h;
}

/// Walks the data in liboctomap's order and counts nodes. Binary (.bt): two bytes per inner
/// node, 2 bits per child: 01 occupied leaf, 10 free leaf, 11 inner node, 00 absent. Full
/// (.ot): per node a float log-odds value and a child bit mask, children following in order.
/// liboctomap reads past the end of a truncated stream and can recurse without bound on
/// garbage, so this check comes first.
class StreamValidator {
 public:
  StreamValidator(const std::string& path, const std::string& bytes, std::size_t offset)
      : path_(path), bytes_(bytes), pos_(offset) {
    if (pos_ > bytes_.size()) Fail(path_, "tree data starts past the end of the file");
  }

  long long CountNodes(bool full) {
    if (pos_ == bytes_.size()) return 0;  // an empty tree is written as no data at all
    count_ = 1;
    if (full) {
      FullNode(0);
    } else {
      Node(0);
    }
    if (full && pos_ != bytes_.size()) Fail(path_, "trailing bytes after the tree data");
    return count_;
  }

 private:
  void FullNode(int depth) {
    if (bytes_.size() - pos_ < sizeof(float) + 1) {
      Fail(path_, "data truncated (ends inside the tree)");
    }
    float value = 0.0F;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(float));
    if (!std::isfinite(value)) Fail(path_, "corrupt data (a node's log-odds is not finite)");
    const auto children = static_cast<unsigned char>(bytes_[pos_ + sizeof(float)]);
    pos_ += sizeof(float) + 1;
    // Leaves at the full depth are nodes of their own here (unlike the binary form's bits).
    if (children != 0 && depth >= kTreeDepth) {
      Fail(path_, "corrupt data (tree deeper than 16 levels)");
    }
    for (unsigned child = 0; child < 8; ++child) {
      if (((children >> child) & 1U) == 0) continue;
      ++count_;
      FullNode(depth + 1);
    }
  }

  void Node(int depth) {
    if (bytes_.size() - pos_ < 2) Fail(path_, "data truncated (ends inside the tree)");
    const auto lo = static_cast<unsigned char>(bytes_[pos_]);
    const auto hi = static_cast<unsigned char>(bytes_[pos_ + 1]);
    pos_ += 2;
    const unsigned bits = lo | (hi << 8U);
    for (unsigned child = 0; child < 8; ++child) {
      const unsigned code = (bits >> (2 * child)) & 3U;
      if (code != 0) ++count_;
      if (code != 3) continue;
      if (depth + 1 >= kTreeDepth) Fail(path_, "corrupt data (tree deeper than 16 levels)");
      Node(depth + 1);
    }
  }

  const std::string& path_;
  const std::string& bytes_;
  std::size_t pos_;
  long long count_ = 0;
};

/// A leaf's cube in double precision from its key (the iterator's coordinates are float,
/// ~1e-6 m off at 30 m, which would make neighbouring leaves overlap).
Aabb LeafCube(const octomap::OcTree& tree, const octomap::OcTree::leaf_iterator& it) {
  const octomap::OcTreeKey key = it.getKey();
  const unsigned depth = it.getDepth();
  Vec3 c;
  for (unsigned a = 0; a < 3; ++a) c[a] = tree.keyToCoord(key[a], depth);
  return Aabb::Centered(c, Vec3::Constant(tree.getNodeSize(depth) / 2));
}

}  // namespace

OccupancyGrid LoadOctomap(const std::string& path, const LoadOptions& options,
                          std::size_t* cropped) {
  if (!std::isfinite(options.resolution) || options.resolution < 0.0) {
    Fail(path, "resolution option must be >= 0 (0 = the tree's own)");
  }
  const std::string bytes = ReadFile(path);
  const Header header = ParseHeader(path, bytes);
  const long long nodes = StreamValidator(path, bytes, header.data_offset).CountNodes(header.full);
  if (nodes != header.size) {
    Fail(path, "header says " + std::to_string(header.size) + " nodes, data holds " +
                   std::to_string(nodes));
  }
  if (nodes == 0) Fail(path, "the tree is empty");

  std::istringstream stream(bytes);
  std::unique_ptr<octomap::OcTree> parsed;
  if (header.full) {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(stream));
    parsed.reset(dynamic_cast<octomap::OcTree*>(any.get()));
    if (parsed == nullptr) Fail(path, "liboctomap could not parse the tree");
    static_cast<void>(any.release());  // Now owned by `parsed`.
  } else {
    parsed = std::make_unique<octomap::OcTree>(header.res);
    if (!parsed->readBinary(stream)) Fail(path, "liboctomap could not parse the tree");
  }
  const octomap::OcTree& tree = *parsed;

  // Known space and the grid box.
  Aabb known;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) known.Extend(LeafCube(tree, it));
  if (options.crop) CheckCropBox(*options.crop, "LoadOctomap: '" + path + "'");
  // Outside the known space nothing was observed: a crop keeps the known space inside it.
  const Aabb box = options.crop ? options.crop->Intersection(known) : known;
  if (box.IsEmpty() || (box.Size().array() <= 0.0).any()) {
    std::ostringstream s;
    s << "the crop box holds none of the tree's known space (which spans (" << known.lo.x() << ", "
      << known.lo.y() << ", " << known.lo.z() << ") to (" << known.hi.x() << ", " << known.hi.y()
      << ", " << known.hi.z() << ") m)";
    Fail(path, s.str());
  }
  const double tree_res = tree.getResolution();
  const double res = options.resolution > 0.0 ? options.resolution : tree_res;
  // The grid of a box: origin snapped down to the tree's lattice, whole voxels up to its top.
  auto grid_of = [&](const Aabb& b, Vec3& origin, Index3& dims) {
    for (int a = 0; a < 3; ++a) {
      origin[a] =
          std::floor(b.lo[a] / tree_res + 1e-6) * tree_res;  // lo is on the lattice up to noise
      const double n = std::ceil((b.hi[a] - origin[a]) / res - 1e-9);
      if (!(n <= 2147483647.0)) Fail(path, "grid too large for the crop box and resolution");
      dims[a] = std::max(1, static_cast<int>(n));
    }
    return static_cast<double>(dims.x()) * dims.y() * dims.z();
  };
  Vec3 origin;
  Index3 dims;
  grid_of(box, origin, dims);
  if (cropped) {
    Vec3 known_origin;
    Index3 known_dims;
    const double all = grid_of(known, known_origin, known_dims);
    const double kept = static_cast<double>(dims.x()) * dims.y() * dims.z();
    *cropped = all > kept ? static_cast<std::size_t>(all - kept) : 0;
  }
  const double voxels = static_cast<double>(dims.x()) * dims.y() * dims.z();
  if (voxels > static_cast<double>(options.max_voxels)) {
    Fail(path, "the grid would have " + std::to_string(static_cast<long long>(voxels)) +
                   " voxels, more than max_voxels (" + std::to_string(options.max_voxels) +
                   "): crop the tree or choose a coarser resolution");
  }
  OccupancyGrid grid(dims, origin, res, options.unknown_as);

  // Per voxel: free volume covered by free leaves, and whether an occupied leaf overlaps it.
  // Overlaps thinner than kSliver (float noise where a leaf face meets a voxel face) are
  // ignored.
  const double kSliver = 1e-6 * res;
  std::vector<double> free_volume(grid.size(), 0.0);
  std::vector<std::uint8_t> occupied(grid.size(), 0);
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const Aabb cube = LeafCube(tree, it);
    const Vec3& lo = cube.lo;
    const Vec3& hi = cube.hi;
    Index3 i0;
    Index3 i1;
    for (int a = 0; a < 3; ++a) {
      i0[a] = std::max(0, static_cast<int>(std::floor((lo[a] - origin[a]) / res)));
      i1[a] = std::min(dims[a] - 1, static_cast<int>(std::floor((hi[a] - origin[a]) / res)));
    }
    const bool occ = tree.isNodeOccupied(*it);
    for (int k = i0.z(); k <= i1.z(); ++k) {
      for (int j = i0.y(); j <= i1.y(); ++j) {
        for (int i = i0.x(); i <= i1.x(); ++i) {
          const Aabb v = grid.VoxelBox(i, j, k);
          const Vec3 overlap = (hi.cwiseMin(v.hi) - lo.cwiseMax(v.lo)).cwiseMax(0.0);
          if ((overlap.array() <= kSliver).any()) continue;
          const std::size_t idx = grid.Index(i, j, k);
          if (occ) {
            occupied[idx] = 1;
          } else {
            free_volume[idx] += overlap.prod();
          }
        }
      }
    }
  }
  const double full = res * res * res * (1.0 - 1e-6);
  for (std::size_t idx = 0; idx < grid.size(); ++idx) {
    if (occupied[idx]) {
      grid.set(idx, Cell::kOccupied);
    } else if (free_volume[idx] >= full) {
      grid.set(idx, Cell::kFree);
    }
  }
  return grid;
}

}  // namespace dfsr::datasets
