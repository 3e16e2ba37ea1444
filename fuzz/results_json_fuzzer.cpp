// Results files (results.jsonl), read by `dfsr merge` and the report tools through ReadJsonLines:
// every key is type-checked; a line it accepts must survive ToJsonLine and come back equal.
#include <cstdlib>

#include "dfsr/reports/results_json.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dfsr::fuzz::WriteScratchFile(data, size, ".jsonl");
  std::vector<dfsr::reports::RunRecord> records;
  try {
    records = dfsr::reports::ReadJsonLines(path);
  } catch (const dfsr::Error&) {
    return 0;
  }
  for (const dfsr::reports::RunRecord& r : records) {
    const std::string line = dfsr::reports::ToJsonLine(r);
    if (dfsr::reports::ToJsonLine(dfsr::reports::FromJsonLine(line)) != line) std::abort();
  }
  return 0;
}
