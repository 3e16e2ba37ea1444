// Variant specs: "name" or "name(key=value, key=value)", e.g. "rils(repr=centres)".
#pragma once

#include <map>
#include <string>

namespace dfsr::variants {

struct VariantSpec {
  std::string name;
  std::map<std::string, std::string> params;  ///< As written; typed by the registry.

  /// Parses a spec; throws dfsr::Error naming the position of a syntax error.
  static VariantSpec Parse(const std::string& text);
  /// Canonical text: name(k=v,...) with keys sorted; just "name" without parameters.
  std::string ToString() const;
};

}  // namespace dfsr::variants
