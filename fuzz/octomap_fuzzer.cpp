// OctoMap trees (.bt binary, .ot full data) through LoadMap, the front end `dfsr roadmap` and
// `--real-map` use: the header and node stream are validated by dfsr before liboctomap parses
// them, so every malformed tree must be a dfsr::Error, never a crash, hang or huge allocation.
#include "dfsr/datasets/map_loader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The format comes from the first line, not the name: one extension reaches both readers.
  const std::string path = dfsr::fuzz::WriteScratchFile(data, size, ".bt");
  dfsr::datasets::MapLoadOptions options;
  options.max_voxels = std::size_t{1} << 22;  // Each input fast; a bigger grid is the same code.
  try {
    dfsr::datasets::LoadMap(path, options);
  } catch (const dfsr::Error&) {
    // A refusal naming the problem: the contract for bad input.
  }
  return 0;
}
