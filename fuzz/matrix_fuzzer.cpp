// Benchmark matrices (`dfsr bench MATRIX`): ParseMatrix type-checks every key, range and
// variant spec and expands the cells; bad input is a dfsr::Error naming the key path.
#include "dfsr/bench/matrix.hpp"
#include "dfsr/variants/registry.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = (dfsr::variants::RegisterBuiltinVariants(), true);
  (void)registered;
  try {
    dfsr::bench::ParseMatrix(dfsr::fuzz::AsText(data, size), "fuzz.json");
  } catch (const dfsr::Error&) {
  }
  return 0;
}
