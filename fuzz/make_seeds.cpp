// dfsr_fuzz_seeds OUT [SCAN.bt]: writes the generated seed corpora, one folder per fuzz target,
// with dfsr's own writers and liboctomap, so the seeds follow the formats as they change and no
// binary file is committed. The committed seeds (fuzz/corpus/) and the real files the run
// script adds (geb079.bt, bench/configs, tests/fixtures) complete them.
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "../tests/support/roadmap_fixture.hpp"
#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/seams.hpp"

namespace fs = std::filesystem;

namespace {

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw dfsr::Error("dfsr_fuzz_seeds: cannot write " + path.string());
}

// A 2 x 2 x 1.5 m piece of a real scan (geb079.bt, if given): its leaves in that box, re-inserted
// at the finest depth. The whole scan is 200 KB and takes seconds per input under ASan.
void WriteRealOctomapSeeds(const fs::path& dir, const std::string& scan) {
  octomap::OcTree real(0.1);
  if (!real.readBinary(scan)) throw dfsr::Error("dfsr_fuzz_seeds: cannot read " + scan);
  double x0, y0, z0, x1, y1, z1;
  real.getMetricMin(x0, y0, z0);
  real.getMetricMax(x1, y1, z1);
  const octomap::point3d lo(static_cast<float>(x0 + 0.4 * (x1 - x0)),
                            static_cast<float>(y0 + 0.4 * (y1 - y0)), static_cast<float>(z0));
  const octomap::point3d hi = lo + octomap::point3d(2.0F, 2.0F, 1.5F);
  octomap::OcTree piece(real.getResolution());
  for (auto it = real.begin_leafs_bbx(lo, hi); it != real.end_leafs_bbx(); ++it)
    piece.updateNode(it.getCoordinate(), real.isNodeOccupied(*it));
  piece.writeBinary((dir / "geb079-piece.bt").string());
  piece.write((dir / "geb079-piece.ot").string());
}

// A 2 m tree at 0.25 m: a floor of occupied leaves, free space above, a pruned free block.
void WriteOctomapSeeds(const fs::path& dir) {
  octomap::OcTree tree(0.25);
  for (double x = 0.125; x < 2.0; x += 0.25)
    for (double y = 0.125; y < 2.0; y += 0.25) {
      tree.updateNode(octomap::point3d(x, y, 0.125), true);
      for (double z = 0.375; z < 1.0; z += 0.25) tree.updateNode(octomap::point3d(x, y, z), false);
    }
  tree.updateNode(octomap::point3d(1.125, 1.125, 0.625), true);
  tree.prune();
  tree.writeBinary((dir / "floor.bt").string());
  tree.write((dir / "floor.ot").string());
}

// The raw voxel format: all three cell values, a non-cubic grid and a non-zero origin.
void WriteVoxelSeeds(const fs::path& dir) {
  dfsr::OccupancyGrid g(dfsr::Index3(5, 4, 3), dfsr::Vec3(-1.0, 0.5, 0.0), 0.2);
  g.FillBox(dfsr::Aabb::FromCorners(dfsr::Vec3(-1.0, 0.5, 0.0), dfsr::Vec3(0.0, 1.3, 0.2)),
            dfsr::Cell::kOccupied);
  g.FillBox(dfsr::Aabb::FromCorners(dfsr::Vec3(-0.2, 0.9, 0.4), dfsr::Vec3(0.0, 1.3, 0.6)),
            dfsr::Cell::kUnknown);
  dfsr::datasets::WriteVoxelFile((dir / "small.voxels").string(), g);
}

// A real roadmap of a 3 x 3 m map with a few blocks: JSON and binary.
void WriteRoadmapSeeds(const fs::path& dir) {
  dfsr::PolyhedronizationOptions po;
  po.seed = 3;
  po.target_coverage = 0.6;
  const dfsr::OccupancyGrid map = dfsr::testing::RandomBlockMap(3, dfsr::Vec3(3, 3, 1.2), 3);
  dfsr::testing::SmallRoadmap s = dfsr::testing::BuildRoadmap(dfsr::CspaceMap::Build(map, 0.2), po,
                                                              "prior", "rils", "brute", "vertex");
  const dfsr::datasets::RoadmapFile file =
      dfsr::datasets::RoadmapFileOf(*s.roadmap, dfsr::datasets::MapInfoOf(map, "fuzz seed", 0.2),
                                    {{"seed", "rils"}, {"stabbing", "brute"}});
  dfsr::datasets::WriteRoadmapJson((dir / "small.json").string(), file);
  dfsr::datasets::WriteRoadmapBinary((dir / "small.dfsrmap").string(), file);
}

// Every registered variant's canonical spec (all parameters), prefixed by its seam's byte.
void WriteVariantSpecSeeds(const fs::path& dir) {
  dfsr::variants::RegisterBuiltinVariants();
  int n = 0;
  for (std::size_t s = 0; s < dfsr::variants::kSeamCount; ++s) {
    const auto seam = static_cast<dfsr::variants::Seam>(s);
    for (const std::string& name : dfsr::variants::VariantNames(seam))
      WriteText(dir / ("spec-" + std::to_string(n++)),
                std::string(1, static_cast<char>(s)) + dfsr::variants::CanonicalSpec(seam, name));
  }
}

// PCD headers: ascii and binary, the two layouts the check reads most.
void WritePcdSeeds(const fs::path& dir) {
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
      "TYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
  WriteText(dir / "ascii.pcd", header + "DATA ascii\n0 0 0\n1 0 0\n0 1 0.5\n");
  std::string binary = header + "DATA binary\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0.5f};
  binary.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  WriteText(dir / "binary.pcd", binary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::cerr << "usage: dfsr_fuzz_seeds OUT_DIR [SCAN.bt]\n";
    return 2;
  }
  const fs::path out(argv[1]);
  try {
    for (const char* t : {"octomap", "voxel_file", "roadmap_file", "variant_spec", "pcd_header"})
      fs::create_directories(out / t);
    WriteOctomapSeeds(out / "octomap");
    if (argc == 3) WriteRealOctomapSeeds(out / "octomap", argv[2]);
    WriteVoxelSeeds(out / "voxel_file");
    WriteRoadmapSeeds(out / "roadmap_file");
    WriteVariantSpecSeeds(out / "variant_spec");
    WritePcdSeeds(out / "pcd_header");
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
