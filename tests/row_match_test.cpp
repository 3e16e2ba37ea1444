// NormalIndex::Match (the warm certificate's row matching by per-piece tables) against
// MatchByNormal's scan: random row lists whose normals come from a small pool (so lists hold
// duplicate normals, within and across them), offsets from a few values (ties), normals with
// -0.0 components that must match their +0.0 twins, and remembered normals that are missing or
// repeated. Every answer must be the scan's: the same success and the same row pointers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/roadmap/row_match.hpp"

namespace dfsr {
namespace {

// Normals as a voxel map's pieces have them (axis-aligned, written with either zero's sign)
// and a few oblique ones.
std::vector<Vec3> NormalPool(Rng& rng) {
  std::vector<Vec3> pool;
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {1.0, -1.0}) {
      Vec3 n = Vec3::Zero();
      n[axis] = sign;
      pool.push_back(n);
      Vec3 m(-0.0, -0.0, -0.0);  // The same normal with negative zeros.
      m[axis] = sign;
      pool.push_back(m);
    }
  for (int i = 0; i < 4; ++i)
    pool.push_back(Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)).normalized());
  return pool;
}

std::vector<Halfspace> RandomRows(Rng& rng, const std::vector<Vec3>& pool, std::size_t max_rows) {
  std::vector<Halfspace> rows(rng.Below(max_rows + 1));
  for (Halfspace& r : rows) {
    r.n = pool[rng.Below(pool.size())];
    r.d = 0.25 * static_cast<double>(rng.Below(4)) - 0.5;  // Few values: many ties.
  }
  return rows;
}

TEST(NormalIndex, MatchesLikeTheScan) {
  Rng rng(20261224);
  NormalIndex index;
  int matched = 0, second_won = 0, tie_to_first = 0, missing = 0, shared = 0;
  // Ids below kRoots are roots: their rows stay across batches (their tables are kept), and
  // now and then one is replaced by another list (its table must be rebuilt).
  constexpr std::size_t kRoots = 3;
  std::vector<std::vector<Halfspace>> pieces(8);
  std::vector<Vec3> pool = NormalPool(rng);
  for (std::size_t r = 0; r < kRoots; ++r) pieces[r] = RandomRows(rng, pool, 12);
  for (int batch = 0; batch < 400; ++batch) {
    // The roots' normals stay in the pool, so they keep matching remembered normals.
    std::vector<Vec3> fresh = NormalPool(rng);
    for (std::size_t i = 12; i < fresh.size(); ++i) pool[i] = fresh[i];
    // A batch's pieces by id; the next batch gives the same ids other rows (recycled ids).
    for (std::size_t i = kRoots; i < pieces.size(); ++i)
      pieces[i] = RandomRows(rng, pool, batch % 3 == 0 ? 60 : 12);
    if (batch % 37 == 36) {  // A new list (another address), of the same size half the time.
      auto& r = pieces[rng.Below(kRoots)];
      std::vector<Halfspace> other = RandomRows(rng, pool, 12);
      if (rng.Below(2) == 0 && !r.empty()) other.resize(r.size(), r.front());
      r = std::move(other);
    }
    index.Clear(pieces.size(), kRoots);
    for (int ask = 0; ask < 40; ++ask) {
      const auto a = static_cast<NodeId>(rng.Below(pieces.size()));
      const auto b = static_cast<NodeId>(rng.Below(pieces.size()));
      const std::span<const Halfspace> first = pieces[static_cast<std::size_t>(a)];
      const std::span<const Halfspace> second = pieces[static_cast<std::size_t>(b)];
      std::vector<Vec3> normals(1 + rng.Below(kLpMaxDim));
      for (Vec3& n : normals)  // Mostly from the pool; sometimes a normal no row has.
        n = rng.Below(8) == 0 ? Vec3(0.6, 0.8, 0.0) : pool[rng.Below(pool.size())];
      std::vector<std::uint32_t> hashes;
      for (const Vec3& n : normals) hashes.push_back(NormalIndex::Hash(n));
      std::array<const Halfspace*, kLpMaxDim> want{}, got{};
      const bool want_ok = MatchByNormal(normals, first, second, want);
      const bool got_ok = index.Match(normals, hashes, a, first, b, second, got);
      ASSERT_EQ(got_ok, want_ok) << "batch " << batch << " ask " << ask;
      if (!want_ok) {
        // Why the scan failed: a normal without a row, or two normals on one row.
        bool none = false;
        for (const Vec3& n : normals) {
          bool any = false;
          for (const auto list : {first, second})
            for (const Halfspace& r : list) any = any || r.n == n;
          none = none || !any;
        }
        ++(none ? missing : shared);
        continue;
      }
      ++matched;
      for (std::size_t u = 0; u < normals.size(); ++u) {
        ASSERT_EQ(got[u], want[u]) << "batch " << batch << " ask " << ask << " normal " << u;
        const bool in_second = want[u] >= second.data() && want[u] < second.data() + second.size();
        if (in_second && a != b) ++second_won;
        // A row of first chosen though second has a row of the same normal and offset.
        if (!in_second)
          for (const Halfspace& r : second)
            if (r.n == normals[u] && r.d == want[u]->d && a != b) {
              ++tie_to_first;
              break;
            }
      }
    }
  }
  // Every case the rule distinguishes came up.
  EXPECT_GT(matched, 1000);
  EXPECT_GT(second_won, 100);
  EXPECT_GT(tie_to_first, 100);
  EXPECT_GT(missing, 100);
  EXPECT_GT(shared, 100);
}

TEST(NormalIndex, NegativeZeroHashesAsZero) {
  EXPECT_EQ(NormalIndex::Hash(Vec3(-0.0, 1.0, -0.0)), NormalIndex::Hash(Vec3(0.0, 1.0, 0.0)));
  EXPECT_NE(NormalIndex::Hash(Vec3(0.0, 1.0, 0.0)), NormalIndex::Hash(Vec3(0.0, -1.0, 0.0)));
}

TEST(NormalIndex, RejectsNoNormalsAndTooMany) {
  NormalIndex index;
  index.Clear(2);
  const std::vector<Halfspace> rows{{Vec3::UnitX(), 1.0}};
  std::array<const Halfspace*, kLpMaxDim> got{};
  EXPECT_FALSE(index.Match({}, {}, 0, rows, 1, rows, got));
  const std::vector<Vec3> five(kLpMaxDim + 1, Vec3::UnitX());
  const std::vector<std::uint32_t> hashes(five.size(), NormalIndex::Hash(Vec3::UnitX()));
  EXPECT_FALSE(index.Match(five, hashes, 0, rows, 1, rows, got));
  EXPECT_FALSE(MatchByNormal(five, rows, rows, got));
}

}  // namespace
}  // namespace dfsr
