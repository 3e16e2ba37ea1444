#include "dfsr/variants/seams.hpp"

#include "dfsr/geometry/types.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::variants {

const std::array<SeamInfo, kSeamCount>& Seams() {
  static const std::array<SeamInfo, kSeamCount> table = {{
      {Seam::kSeedGenerator, "seed_generator", "seed-generator", "seed", "seed generator",
       "grows one convex polytope of free space from a seed point inside a local box"},
      {Seam::kRedundancy, "redundancy", "redundancy", "redundancy", "redundancy check",
       "decides whether a decomposition piece lies inside another (and is dropped)"},
      {Seam::kStabbing, "stabbing", "stabbing", "stabbing", "stabbing index",
       "finds the roots whose bounding boxes a point or a box meets"},
      {Seam::kGraphUpdate, "graph_update", "graph-update", "graph_update", "graph updater",
       "brings the navigation graph up to date after an event"},
      {Seam::kQuery, "query", "query", "query", "stabbing query",
       "how the stabbing index is asked for an obstacle's candidate roots"},
      {Seam::kDoor, "door", "door", "door", "door point",
       "where on the intersection of two adjacent leaves the door goes"},
  }};
  return table;
}

const SeamInfo& InfoOf(Seam s) { return Seams()[static_cast<std::size_t>(s)]; }

namespace {

template <class Field>
Seam Lookup(std::string_view name, Field field, const char* what) {
  std::string valid;
  for (const SeamInfo& info : Seams()) {
    if (name == info.*field) return info.seam;
    valid += (valid.empty() ? "" : ", ") + std::string(info.*field);
  }
  throw Error("unknown " + std::string(what) + " '" + std::string(name) + "'; valid: " + valid);
}

}  // namespace

Seam SeamFromKey(std::string_view key) { return Lookup(key, &SeamInfo::key, "seam"); }

Seam SeamFromRecord(std::string_view record) {
  return Lookup(record, &SeamInfo::record, "seam record name");
}

std::string CanonicalSpec(Seam s, const std::string& text) {
  RegisterBuiltinVariants();
  return WithRegistry(s, [&](const auto& r) { return r.Canonical(text); });
}

std::vector<std::string> VariantNames(Seam s) {
  RegisterBuiltinVariants();
  return WithRegistry(s, [](const auto& r) { return r.names(); });
}

SeamSpecs& SeamSpecs::Set(Seam s, const std::string& text) {
  specs_[static_cast<std::size_t>(s)] = CanonicalSpec(s, text);
  return *this;
}

bool SeamSpecs::complete() const {
  for (const std::string& s : specs_)
    if (s.empty()) return false;
  return true;
}

std::map<std::string, std::string> SeamSpecs::ToRecordMap() const {
  std::map<std::string, std::string> out;
  for (const SeamInfo& info : Seams())
    if (!(*this)[info.seam].empty()) out[info.record] = (*this)[info.seam];
  return out;
}

}  // namespace dfsr::variants
