// The PCD header check (datasets/src/pcd_header.cpp) that runs before Open3D decodes a .pcd
// file: Open3D trusts the header, so dfsr checks FIELDS, SIZE, TYPE, COUNT, POINTS and the data
// length (ascii, binary, binary_compressed) itself. Bad headers must be a dfsr::Error.
#include "fuzz_input.hpp"
#include "pcd_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dfsr::fuzz::WriteScratchFile(data, size, ".pcd");
  try {
    dfsr::datasets::detail::CheckPcdHeader(path);
  } catch (const dfsr::Error&) {
  }
  return 0;
}
