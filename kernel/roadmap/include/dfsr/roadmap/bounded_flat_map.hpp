// A map of at most `capacity` entries that starts afresh (forgets everything) when an assignment
// finds it full: the semantics of std::unordered_map with `if (size() >= capacity) clear();`
// before each `map[key] = value`, so any sequence of Find/Assign answers exactly as that map
// does. Flat storage: entries in one vector, an open-addressing index (linear probing, at most
// half full) into it; no allocation per entry, clearing resets the index.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace dfsr {

template <class Key, class Value, class Hash>
class BoundedFlatMap {
 public:
  explicit BoundedFlatMap(std::size_t capacity) : capacity_(capacity) {
    std::size_t slots = 2;
    while (slots < 2 * capacity_) slots *= 2;
    mask_ = slots - 1;
  }

  /// The value last assigned to key since the last fresh start, or nullptr.
  const Value* Find(const Key& key) const { return Find(key, Hash{}(key)); }
  /// Find with hash = Hash{}(key) given (a caller that looks up and assigns one key hashes once).
  const Value* Find(const Key& key, std::size_t hash) const {
    if (entries_.empty()) return nullptr;
    for (std::size_t s = hash & mask_;; s = (s + 1) & mask_) {
      const std::uint32_t e = index_[s];
      if (e == kEmpty) return nullptr;
      if (entries_[e].first == key) return &entries_[e].second;
    }
  }

  /// map[key] = value, after a fresh start if the map holds `capacity` entries.
  void Assign(const Key& key, const Value& value) { Assign(key, value, Hash{}(key)); }
  /// Assign with hash = Hash{}(key) given.
  void Assign(const Key& key, const Value& value, std::size_t hash) {
    if (entries_.size() >= capacity_) Clear();
    if (index_.empty()) index_.assign(mask_ + 1, kEmpty);  // First use: allocate.
    std::size_t s = hash & mask_;
    for (;; s = (s + 1) & mask_) {
      const std::uint32_t e = index_[s];
      if (e == kEmpty) break;
      if (entries_[e].first == key) {
        entries_[e].second = value;
        return;
      }
    }
    index_[s] = static_cast<std::uint32_t>(entries_.size());
    entries_.emplace_back(key, value);
  }

  /// Allocates and fills the index now (its size is fixed by the capacity), not at the first
  /// assignment. The entries still grow by doubling: a buffer of `capacity` entries reserved up
  /// front would be fresh memory whose pages are touched for the first time event after event
  /// as it fills, where doubled buffers can reuse freed memory already touched (measured slower:
  /// docs/MEASUREMENTS.md, "t_d, the cold first event"). The same answers with or without it.
  void AllocateIndex() {
    if (index_.empty()) index_.assign(mask_ + 1, kEmpty);
  }

  void Clear() {
    entries_.clear();
    if (!index_.empty()) index_.assign(mask_ + 1, kEmpty);
  }
  std::size_t size() const { return entries_.size(); }

 private:
  static constexpr std::uint32_t kEmpty = ~std::uint32_t{0};
  std::size_t capacity_;
  std::size_t mask_ = 0;
  std::vector<std::pair<Key, Value>> entries_;
  std::vector<std::uint32_t> index_;  ///< Slot -> entry, kEmpty where none.
};

}  // namespace dfsr
