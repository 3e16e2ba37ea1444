#include "dfsr/variants/capabilities.hpp"

#include <algorithm>

#include "dfsr/geometry/types.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::variants {

const char* CapabilityName(Capability c) {
  switch (c) {
    case Capability::kPointQueries:
      return "point queries";
    case Capability::kBoxQueries:
      return "box queries";
    case Capability::kExactQuery:
      return "an exact query";
    case Capability::kBallCentreDoors:
      return "largest-ball doors";
    case Capability::kExactContainment:
      return "exact containment";
  }
  return "?";
}

bool Capabilities::Provides(Capability c) const {
  return std::find(provides.begin(), provides.end(), c) != provides.end();
}

CapabilitiesFn Declares(Capabilities c) {
  return [c = std::move(c)](const ParamValues&) { return c; };
}

Capabilities CapabilitiesOf(Seam s, const std::string& spec) {
  RegisterBuiltinVariants();
  return WithRegistry(s, [&](const auto& r) { return r.CapabilitiesOf(spec); });
}

std::string Incompatibility(const SeamSpecs& specs,
                            const std::array<Capabilities, kSeamCount>& declared) {
  for (const SeamInfo& info : Seams()) {
    const std::string& spec = specs[info.seam];
    if (spec.empty()) continue;
    for (const Need& need : declared[static_cast<std::size_t>(info.seam)].needs) {
      const std::string& other = specs[need.seam];
      if (other.empty() || declared[static_cast<std::size_t>(need.seam)].Provides(need.capability))
        continue;
      const std::string uses =
          need.uses.empty() ? "needs " + std::string(CapabilityName(need.capability)) : need.uses;
      return std::string(info.title) + " '" + spec + "' " + uses + ", which " +
             InfoOf(need.seam).title + " '" + other + "' does not give; " + need.fix;
    }
  }
  return "";
}

std::string Incompatibility(const SeamSpecs& specs) {
  std::array<Capabilities, kSeamCount> declared;
  for (const SeamInfo& info : Seams())
    if (!specs[info.seam].empty())
      declared[static_cast<std::size_t>(info.seam)] = CapabilitiesOf(info.seam, specs[info.seam]);
  return Incompatibility(specs, declared);
}

void RequireCompatible(const SeamSpecs& specs) {
  const std::string why = Incompatibility(specs);
  if (!why.empty()) throw Error(why);
}

}  // namespace dfsr::variants
