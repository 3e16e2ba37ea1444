// One string-keyed registry per seam. Variants are registered explicitly from
// RegisterBuiltinVariants() (self-registering statics are dropped by static linking). An entry
// declares the variant's parameters and capabilities; the registry stamps every variant it
// creates with its canonical spec (SeamVariant::spec), so no variant writes its own.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dfsr/geometry/types.hpp"
#include "dfsr/roadmap/door_point.hpp"
#include "dfsr/roadmap/graph_updater.hpp"
#include "dfsr/roadmap/redundancy_check.hpp"
#include "dfsr/roadmap/seed_generator.hpp"
#include "dfsr/roadmap/stabbing_index.hpp"
#include "dfsr/roadmap/stabbing_query.hpp"
#include "dfsr/variants/capabilities.hpp"
#include "dfsr/variants/parameters.hpp"
#include "dfsr/variants/spec.hpp"

namespace dfsr::variants {

template <class Base>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Base>(const ParamValues&)>;
  struct Entry {
    std::string name;
    std::string summary;
    std::vector<ParamDecl> params;
    Factory factory;
    /// What the variant provides to and needs from the other seams (capabilities.hpp);
    /// empty: nothing.
    CapabilitiesFn capabilities = {};
  };

  explicit Registry(std::string seam) : seam_(std::move(seam)) {}
  void Register(Entry e);
  /// Creates from a spec string, stamped with its canonical spec; throws dfsr::Error for an
  /// unknown name (listing the valid ones) or a bad parameter (listing the declared ones).
  std::unique_ptr<Base> Create(const std::string& text) const;
  /// Canonical spec with every parameter (defaults filled in).
  std::string Canonical(const std::string& text) const;
  /// The entry's capability declaration for the spec's parameters; throws as Create does.
  Capabilities CapabilitiesOf(const std::string& text) const;
  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<std::string> names() const;
  const std::string& seam() const { return seam_; }
  const Entry& Find(const std::string& name) const;

 private:
  std::string seam_;
  std::vector<Entry> entries_;
};

Registry<SeedGenerator>& SeedGenerators();
Registry<RedundancyCheck>& RedundancyChecks();
Registry<StabbingIndex>& StabbingIndexes();
Registry<GraphUpdater>& GraphUpdaters();
Registry<StabbingQuery>& StabbingQueries();
Registry<DoorPoint>& DoorPoints();

/// Calls f(registry) with the registry of seam s: the one place that maps a Seam to its
/// registry (f is generic over the registry type and returns the same type for all).
template <class F>
decltype(auto) WithRegistry(Seam s, F&& f) {
  switch (s) {
    case Seam::kSeedGenerator:
      return f(SeedGenerators());
    case Seam::kRedundancy:
      return f(RedundancyChecks());
    case Seam::kStabbing:
      return f(StabbingIndexes());
    case Seam::kGraphUpdate:
      return f(GraphUpdaters());
    case Seam::kQuery:
      return f(StabbingQueries());
    case Seam::kDoor:
      return f(DoorPoints());
  }
  throw Error("WithRegistry: no such seam");
}

/// Registers every built-in variant (idempotent). Call once at start-up.
void RegisterBuiltinVariants();

/// `dfsr list-variants` text: every seam, name, summary and parameter.
std::string DescribeVariants();

}  // namespace dfsr::variants
