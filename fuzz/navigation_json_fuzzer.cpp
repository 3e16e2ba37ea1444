// Navigation trials (navigation.jsonl, read by `dfsr navigate --import` through
// NavigationTrialFromJson), pictures included: every key is type-checked; the pictures of a line
// it accepts must survive PicturesToJson and come back equal, and so must each snapshot as the
// results database stores it (one row per snapshot).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "dfsr/geometry/types.hpp"  // dfsr::Error, the one refusal a target accepts
#include "dfsr/reports/navigation_record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  dfsr::reports::NavigationTrialRecord trial;
  try {
    trial = dfsr::reports::NavigationTrialFromJson(line);
  } catch (const dfsr::Error&) {
    return 0;
  }
  const std::string pictures = dfsr::reports::PicturesToJson(trial.pictures);
  if (dfsr::reports::PicturesToJson(dfsr::reports::PicturesFromJson(pictures)) != pictures)
    std::abort();
  for (const dfsr::reports::NavigationSnapshot& s : trial.pictures.snapshots) {
    const std::string row = dfsr::reports::SnapshotToJson(s);
    if (dfsr::reports::SnapshotToJson(dfsr::reports::SnapshotFromJson(row)) != row) std::abort();
  }
  return 0;
}
