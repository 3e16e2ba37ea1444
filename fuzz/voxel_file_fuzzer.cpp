// dfsr's raw voxel format (.voxels, docs/FORMATS.md) through LoadMap: header fields, data
// length and voxel bytes are all checked; anything else is a dfsr::Error.
#include "dfsr/datasets/map_loader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dfsr::fuzz::WriteScratchFile(data, size, ".voxels");
  try {
    dfsr::datasets::LoadMap(path);
  } catch (const dfsr::Error&) {
  }
  return 0;
}
