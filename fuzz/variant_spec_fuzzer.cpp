// Variant specs ("segment_tree(leaf=8)"): the spec parser, then the registry of a seam chosen by
// the first byte, which types the parameters and creates the variant. A parsed spec must print
// and parse back to itself.
#include <cstdlib>

#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/seams.hpp"
#include "dfsr/variants/spec.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = (dfsr::variants::RegisterBuiltinVariants(), true);
  (void)registered;
  if (size == 0) return 0;
  const auto seam = static_cast<dfsr::variants::Seam>(data[0] % dfsr::variants::kSeamCount);
  const std::string text = dfsr::fuzz::AsText(data + 1, size - 1);
  try {
    const dfsr::variants::VariantSpec spec = dfsr::variants::VariantSpec::Parse(text);
    const dfsr::variants::VariantSpec again = dfsr::variants::VariantSpec::Parse(spec.ToString());
    if (again.name != spec.name || again.params != spec.params) std::abort();
  } catch (const dfsr::Error&) {
    return 0;
  }
  try {
    dfsr::variants::WithRegistry(seam, [&](auto& registry) {
      registry.Canonical(text);
      registry.CapabilitiesOf(text);
      registry.Create(text);
      return 0;
    });
  } catch (const dfsr::Error&) {
  }
  return 0;
}
