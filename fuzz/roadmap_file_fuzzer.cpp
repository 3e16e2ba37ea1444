// Roadmap files, JSON and binary DFSRMAP (told apart by the magic): ReadRoadmapFile validates
// structure, checksum and consistency. A file it accepts must also convert to polytopes and
// write back to the same model (the round trip the format promises).
#include <cstdlib>

#include "dfsr/datasets/roadmap_file.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dfsr::fuzz::WriteScratchFile(data, size, ".dfsrmap");
  dfsr::datasets::RoadmapFile file;
  try {
    file = dfsr::datasets::ReadRoadmapFile(path);
  } catch (const dfsr::Error&) {
    return 0;
  }
  for (const dfsr::datasets::RoadmapFileNode& node : file.nodes) dfsr::datasets::PolytopeOf(node);
  file.Leaves();
  // Accepted files survive both writers bit for bit.
  for (const char* extension : {".json", ".dfsrmap"}) {
    const std::string copy = path + "-copy" + extension;
    dfsr::datasets::WriteRoadmapFile(copy, file);
    if (!(dfsr::datasets::ReadRoadmapFile(copy) == file)) std::abort();
  }
  return 0;
}
