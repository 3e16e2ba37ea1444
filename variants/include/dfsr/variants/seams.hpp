// The seams of dfsr, in one table: the CLI (flags and help), benchmark matrices (keys and
// expansion order), named configurations, the scenario runner, the results database and the
// reports all read it. Adding a seam is one row here (and its enumerator), its abstract base
// (kernel/roadmap, on SeamVariant), its registry (registry.hpp: the accessor and its
// WithRegistry case; registry.cpp; builtin_variants.cpp), its spec in each named configuration
// (bench/src/named_configs.cpp), and the code that consumes the created variant (RunScenario).
// Matrices, the results database and the reports need nothing. A new seam adds a key to every
// matrix cell's canonical JSON, so cell keys change: stored results are not found again.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace dfsr::variants {

/// The canonical order: matrices expand configurations in it (the last seam varies fastest),
/// so cell indexes depend on it. Append new seams; do not reorder.
enum class Seam : std::uint8_t {
  kSeedGenerator,
  kRedundancy,
  kStabbing,
  kGraphUpdate,
  kQuery,
  kDoor,
};
inline constexpr std::size_t kSeamCount = 6;

struct SeamInfo {
  Seam seam;
  const char* key;     ///< Matrix key and RunConfig name ("seed_generator").
  const char* flag;    ///< CLI option without the dashes ("seed-generator").
  const char* record;  ///< Name in RunRecord::variants, results.jsonl and the database ("seed").
  const char* title;   ///< Human name for tables and help ("seed generator").
  const char* help;    ///< One line for --help and list-variants.
};

/// Every seam, in the canonical order.
const std::array<SeamInfo, kSeamCount>& Seams();
const SeamInfo& InfoOf(Seam s);
/// The seam with this matrix key; throws dfsr::Error listing the valid keys.
Seam SeamFromKey(std::string_view key);
/// The seam with this record name (results.jsonl, database); throws dfsr::Error listing them.
Seam SeamFromRecord(std::string_view record);

/// Registry operations by seam, for code that treats every seam alike. Both register the
/// built-in variants first.
/// The canonical spec (every parameter, defaults filled in); throws dfsr::Error for an unknown
/// name or a bad parameter, naming the seam.
std::string CanonicalSpec(Seam s, const std::string& text);
std::vector<std::string> VariantNames(Seam s);

/// One canonical spec per seam: a whole variant combination, as a value.
class SeamSpecs {
 public:
  /// Every seam empty (not yet chosen).
  SeamSpecs() = default;

  const std::string& operator[](Seam s) const { return specs_[static_cast<std::size_t>(s)]; }
  /// Stores the canonical form of `text` (CanonicalSpec); throws dfsr::Error as it does.
  SeamSpecs& Set(Seam s, const std::string& text);
  /// True once every seam has a spec.
  bool complete() const;
  /// record name -> spec, every seam that has one (RunRecord::variants).
  std::map<std::string, std::string> ToRecordMap() const;

  friend bool operator==(const SeamSpecs&, const SeamSpecs&) = default;

 private:
  std::array<std::string, kSeamCount> specs_;
};

}  // namespace dfsr::variants
