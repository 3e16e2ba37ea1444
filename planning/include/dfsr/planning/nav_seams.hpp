// The navigation seams, in one small table in the style of variants/seams.hpp: the planning
// stack's own extension points, kept apart from the roadmap's seam table because they are not
// keys of the roadmap benchmark (`dfsr bench`) but of `dfsr navigate`. Each has a registry
// (variants::Registry: specs `name(param=value)`, declared parameters, clear errors).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "dfsr/planning/linear_solver.hpp"
#include "dfsr/planning/path_search.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::planning {

/// Canonical order (append only).
enum class NavSeam : std::uint8_t {
  kSearch,        ///< Path search over the navigation graph.
  kLinearSolver,  ///< The SPD solver under the trajectory QP.
};
inline constexpr std::size_t kNavSeamCount = 2;

struct NavSeamInfo {
  NavSeam seam;
  const char* key;       ///< Matrix key, CLI flag and record name ("search").
  const char* title;     ///< Human name ("path search").
  const char* help;      ///< One line for --help and list-variants.
  const char* fallback;  ///< The default spec.
};

const std::array<NavSeamInfo, kNavSeamCount>& NavSeams();
const NavSeamInfo& InfoOf(NavSeam s);
/// Throws dfsr::Error listing the valid keys.
NavSeam NavSeamFromKey(std::string_view key);

variants::Registry<PathSearch>& PathSearches();
variants::Registry<LinearSolver>& LinearSolvers();

/// Registers the built-in navigation variants (idempotent).
void RegisterNavigationVariants();
/// The canonical spec of `text` for seam s; throws dfsr::Error as the registry does.
std::string CanonicalNavSpec(NavSeam s, const std::string& text);
/// `dfsr list-variants` text for the navigation seams.
std::string DescribeNavigationVariants();

/// One canonical spec per navigation seam (defaults: each seam's fallback).
class NavSpecs {
 public:
  NavSpecs();
  const std::string& operator[](NavSeam s) const { return specs_[static_cast<std::size_t>(s)]; }
  NavSpecs& Set(NavSeam s, const std::string& text);
  /// key -> spec, for records.
  std::map<std::string, std::string> ToRecordMap() const;
  friend bool operator==(const NavSpecs&, const NavSpecs&) = default;

 private:
  std::array<std::string, kNavSeamCount> specs_;
};

}  // namespace dfsr::planning
