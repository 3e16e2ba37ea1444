// BoundedFlatMap (the door builder's warm-start memory) against the map it replaced: an
// std::unordered_map cleared when an assignment finds it full. Random assignments and look-ups
// over a small key space, with a capacity small enough that it starts afresh many times, and a
// poor hash (many collisions, probe chains across the wrap-around): every look-up must answer
// the same value or the same absence.
#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <unordered_map>

#include "dfsr/roadmap/bounded_flat_map.hpp"

namespace dfsr {
namespace {

struct PoorHash {
  std::size_t operator()(int k) const { return static_cast<std::size_t>(k % 7); }
};
struct GoodHash {
  std::size_t operator()(int k) const { return std::hash<int>{}(k); }
};

template <class Hash>
void ExpectSameAsClearedUnorderedMap(unsigned seed, std::size_t capacity, int keys,
                                     bool index_first = false) {
  std::mt19937 rng(seed);
  BoundedFlatMap<int, long, Hash> flat(capacity);
  if (index_first) flat.AllocateIndex();  // Allocated up front: the same answers.
  std::unordered_map<int, long> ref;
  std::uniform_int_distribution<int> key(0, keys - 1), op(0, 2);
  std::size_t fresh_starts = 0;
  for (long step = 0; step < 20000; ++step) {
    const int k = key(rng);
    if (op(rng) == 0) {
      if (ref.size() >= capacity) {
        ref.clear();
        ++fresh_starts;
      }
      ref[k] = step;
      // Both forms: the hash computed by the map, or given by the caller.
      if (step % 2 == 0)
        flat.Assign(k, step);
      else
        flat.Assign(k, step, Hash{}(k));
    } else {
      const long* got = step % 3 == 0 ? flat.Find(k, Hash{}(k)) : flat.Find(k);
      const auto it = ref.find(k);
      ASSERT_EQ(got != nullptr, it != ref.end()) << "seed " << seed << " step " << step;
      if (got) ASSERT_EQ(*got, it->second) << "seed " << seed << " step " << step;
    }
    ASSERT_EQ(flat.size(), ref.size()) << "seed " << seed << " step " << step;
  }
  EXPECT_GT(fresh_starts, 10U);  // The clear-when-full order was exercised.
}

TEST(BoundedFlatMap, AnswersAsAnUnorderedMapClearedWhenFull) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    ExpectSameAsClearedUnorderedMap<GoodHash>(seed, 37, 200);
    ExpectSameAsClearedUnorderedMap<PoorHash>(seed, 37, 200);
    ExpectSameAsClearedUnorderedMap<GoodHash>(seed, 64, 100);  // Capacity a power of two.
    ExpectSameAsClearedUnorderedMap<GoodHash>(seed, 37, 200, /*index_first=*/true);
    ExpectSameAsClearedUnorderedMap<PoorHash>(seed, 64, 100, /*index_first=*/true);
  }
}

}  // namespace
}  // namespace dfsr
