// What every fuzz target shares: libFuzzer hands bytes, dfsr's readers take files, and a reader
// may refuse an input only with dfsr::Error.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "dfsr/geometry/types.hpp"  // dfsr::Error, the one refusal a target accepts

namespace dfsr::fuzz {

/// Writes `data` to this process's scratch file (in $TMPDIR, else /tmp) named with `extension`
/// (the readers dispatch on it) and returns its path. One file per process and extension,
/// overwritten by every input, so a run leaves one small file behind, never thousands.
inline std::string WriteScratchFile(const std::uint8_t* data, std::size_t size,
                                    const std::string& extension) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") +
                           "/dfsr-fuzz-" + std::to_string(::getpid()) + extension;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // The harness's own failure, not the reader's: stop loudly.
  return path;
}

/// The input as text (the parsers that take a string).
inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace dfsr::fuzz
