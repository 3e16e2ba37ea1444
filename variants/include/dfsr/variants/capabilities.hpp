// What a variant declares in its registry entry about itself, so that a combination of
// variants that cannot run together is refused before any work: what it provides to the other
// seams and what it needs from them (which may depend on its parameters).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dfsr/variants/parameters.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::variants {

enum class Capability : std::uint8_t {
  kPointQueries,      ///< Stabbing index: answers QueryPoint.
  kBoxQueries,        ///< Stabbing index: answers QueryBox.
  kExactQuery,        ///< Stabbing query: returns every root meeting the box (exact safety).
  kBallCentreDoors,   ///< Door point: the door is always the largest ball's centre.
  kExactContainment,  ///< Redundancy check: meets the containment contract exactly.
};

/// "point queries", "largest-ball doors", ...: for messages.
const char* CapabilityName(Capability c);

/// A capability a variant needs from the variant of another seam.
struct Need {
  Seam seam;              ///< The seam whose variant must provide it.
  Capability capability;  ///< What it must provide.
  std::string fix;        ///< How a user resolves a refusal ("use --door chebyshev, or ...").
  /// What the need is for, as the refusal says it ("reuses largest-ball doors"); empty:
  /// "needs <capability>".
  std::string uses = {};
};

/// One variant's declaration (for its parameters).
struct Capabilities {
  std::vector<Capability> provides;
  std::vector<Need> needs;

  bool Provides(Capability c) const;
};

/// A registry entry's declaration: a function of the variant's parameters (prior needs
/// largest-ball doors only with reuse_doors=true). Empty: provides and needs nothing.
using CapabilitiesFn = std::function<Capabilities(const ParamValues&)>;

/// The same declaration for any parameters.
CapabilitiesFn Declares(Capabilities c);

/// The declaration of a variant spec of a seam (its registry entry for its parameters); throws
/// dfsr::Error as CanonicalSpec does.
Capabilities CapabilitiesOf(Seam s, const std::string& spec);

/// Why the combination cannot run, naming both specs, the missing capability and the fix; ""
/// if it can. Seams without a spec are skipped.
std::string Incompatibility(const SeamSpecs& specs);
/// The same with the declarations given (one per seam, in Seams() order): for stand-in
/// variants that are not registered.
std::string Incompatibility(const SeamSpecs& specs,
                            const std::array<Capabilities, kSeamCount>& declared);
/// Throws dfsr::Error with Incompatibility(specs) unless it is "".
void RequireCompatible(const SeamSpecs& specs);

}  // namespace dfsr::variants
