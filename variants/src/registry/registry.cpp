#include "dfsr/variants/registry.hpp"

#include <sstream>

#include "dfsr/variants/registry_impl.hpp"

namespace dfsr::variants {

template class Registry<SeedGenerator>;
template class Registry<RedundancyCheck>;
template class Registry<StabbingIndex>;
template class Registry<GraphUpdater>;
template class Registry<StabbingQuery>;
template class Registry<DoorPoint>;

Registry<SeedGenerator>& SeedGenerators() {
  static Registry<SeedGenerator> r(InfoOf(Seam::kSeedGenerator).record);
  return r;
}
Registry<RedundancyCheck>& RedundancyChecks() {
  static Registry<RedundancyCheck> r(InfoOf(Seam::kRedundancy).record);
  return r;
}
Registry<StabbingIndex>& StabbingIndexes() {
  static Registry<StabbingIndex> r(InfoOf(Seam::kStabbing).record);
  return r;
}
Registry<GraphUpdater>& GraphUpdaters() {
  static Registry<GraphUpdater> r(InfoOf(Seam::kGraphUpdate).record);
  return r;
}
Registry<StabbingQuery>& StabbingQueries() {
  static Registry<StabbingQuery> r(InfoOf(Seam::kQuery).record);
  return r;
}
Registry<DoorPoint>& DoorPoints() {
  static Registry<DoorPoint> r(InfoOf(Seam::kDoor).record);
  return r;
}

std::string DescribeVariants() {
  RegisterBuiltinVariants();
  std::ostringstream s;
  for (const SeamInfo& info : Seams())
    WithRegistry(info.seam, [&](const auto& r) { AppendDescription(s, r); });
  return s.str();
}

}  // namespace dfsr::variants
