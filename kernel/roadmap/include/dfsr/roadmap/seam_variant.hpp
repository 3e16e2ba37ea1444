// What every seam variant (seed generator, redundancy check, stabbing index, graph updater,
// stabbing query, door point) has in common: the canonical spec it is named by.
#pragma once

#include <string>
#include <utility>

namespace dfsr {

/// Base of the six seam interfaces. The spec ("iris(max_iterations=100,...)") is what results,
/// reports and error messages name a variant by. variants::Registry::Create stamps it with the
/// canonical spec it created the variant from, so no variant writes its own; a variant
/// constructed directly (a test's stand-in) is named kUnregistered until StampSpec is called.
class SeamVariant {
 public:
  static constexpr const char* kUnregistered = "unregistered";

  /// The canonical spec (every parameter, defaults filled in) the variant was created from.
  const std::string& spec() const { return spec_; }
  /// Sets the spec; the registry calls it once on every variant it creates.
  void StampSpec(std::string spec) { spec_ = std::move(spec); }

 protected:
  SeamVariant() = default;
  ~SeamVariant() = default;
  SeamVariant(const SeamVariant&) = default;
  SeamVariant& operator=(const SeamVariant&) = default;

 private:
  std::string spec_ = kUnregistered;
};

}  // namespace dfsr
