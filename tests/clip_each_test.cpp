// ClipEach and Piece::ClippedEach (a decomposition's pieces clipped from one conversion of
// the parent's geometry) give Clip's and Piece::Clipped's results bit for bit, including the
// unchanged and empty cases. Their pieces against CGAL: tests/cgal/geometry_oracle_test.cpp.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/polytope_geometry.hpp"
#include "dfsr/roadmap/piece.hpp"
#include "random_polytopes.hpp"
#include "support/same_bits.hpp"

namespace dfsr {
namespace {

using testing::ExpectSameBits;
using testing::SameBits;

// The six cuts of a random box near the polytope (some pieces cut, some empty, some the whole
// polytope), plus a plane that misses it and one that removes it.
std::vector<Halfspace> RandomCuts(Rng& rng, const PolytopeGeometry& g) {
  const Vec3 c = g.centroid + g.radius * rng.Uniform(0, 1.5) * testing::RandomUnit(rng);
  const Obb box{c, testing::RandomRotation(rng),
                Vec3(rng.Uniform(0.05, 2), rng.Uniform(0.05, 2), rng.Uniform(0.05, 2))};
  std::vector<Halfspace> cuts;
  for (const Halfspace& f : box.Faces()) cuts.push_back(f.Flipped());
  const Vec3 n = testing::RandomUnit(rng);
  cuts.push_back({n, n.dot(g.centroid) + 2 * g.radius});  // Misses: unchanged.
  cuts.push_back({n, n.dot(g.centroid) - 2 * g.radius});  // Removes everything: empty.
  return cuts;
}

TEST(ClipEach, SameBitsAsClipOneByOne) {
  Rng rng(19);
  std::vector<PolytopeGeometry> each;
  int cut = 0, empty = 0, unchanged = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    const Polytope p = RemoveRedundantRows(rp.poly);
    const PolytopeGeometry g = ComputeGeometry(p);
    const std::vector<Halfspace> cuts = RandomCuts(rng, g);
    const int row = static_cast<int>(p.size());
    ClipEach(g, p.rows(), cuts, row, each);
    ASSERT_EQ(each.size(), cuts.size());
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      const PolytopeGeometry one = Clip(g, p.rows(), cuts[k], row);
      ExpectSameBits(each[k], one, "trial " + std::to_string(trial) + " cut " + std::to_string(k));
      if (one.empty())
        ++empty;
      else if (one.faces.size() == g.faces.size() && one.faces.back().row != row)
        ++unchanged;
      else
        ++cut;
    }
  }
  // Every case was exercised.
  EXPECT_GT(cut, 400);
  EXPECT_GT(empty, 400);
  EXPECT_GT(unchanged, 400);
  ClipEach(PolytopeGeometry{}, {}, std::vector<Halfspace>(3), 0, each);
  ASSERT_EQ(each.size(), 3u);
  for (const PolytopeGeometry& e : each) EXPECT_TRUE(e.empty());
}

TEST(ClipEach, PiecesSameBitsAsClipped) {
  Rng rng(23);
  std::vector<Piece> each;
  for (int trial = 0; trial < 200; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    const Piece parent = Piece::FromPolytope(rp.poly);
    const std::vector<Halfspace> cuts = RandomCuts(rng, parent.geometry);
    parent.ClippedEach(cuts, each);
    ASSERT_EQ(each.size(), cuts.size());
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      const Piece one = parent.Clipped(cuts[k]);
      const std::string what = "trial " + std::to_string(trial) + " cut " + std::to_string(k);
      ASSERT_EQ(each[k].poly.size(), one.poly.size()) << what;
      for (std::size_t i = 0; i < one.poly.size(); ++i) {
        EXPECT_TRUE(SameBits(each[k].poly.row(i).n, one.poly.row(i).n) &&
                    SameBits(each[k].poly.row(i).d, one.poly.row(i).d))
            << what;
      }
      ExpectSameBits(each[k].geometry, one.geometry, what);
      // Faces index the compacted rows, and the cut is among them when it bounds a face.
      for (const PolytopeFace& f : one.geometry.faces)
        ASSERT_LT(static_cast<std::size_t>(f.row), one.poly.size()) << what;
    }
  }
}

// ClippedEach resets the caller's slots in place (a dropped piece's rows keep their storage):
// a buffer reused as DecomposeLeaf reuses it, with a varying number of cuts and some pieces
// moved out in between, gives what a fresh buffer and Clipped give.
TEST(ClipEach, ReusedPieceBufferSameBitsAsFresh) {
  Rng rng(29);
  std::vector<Piece> reused;
  std::vector<Piece> taken;
  int nonempty = 0, empty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    const Piece parent = trial % 25 == 0 ? Piece{} : Piece::FromPolytope(rp.poly);
    std::vector<Halfspace> cuts =
        RandomCuts(rng, parent.empty() ? Piece::FromPolytope(rp.poly).geometry : parent.geometry);
    cuts.resize(rng.Below(static_cast<std::uint64_t>(cuts.size()) + 1));
    for (Piece& q : reused)  // Kept pieces leave the buffer moved from.
      if (rng.Below(2) == 0) taken.push_back(std::move(q));
    parent.ClippedEach(cuts, reused);
    std::vector<Piece> fresh;
    parent.ClippedEach(cuts, fresh);
    ASSERT_EQ(reused.size(), cuts.size());
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      const std::string what = "trial " + std::to_string(trial) + " cut " + std::to_string(k);
      const Piece one = parent.empty() ? Piece{} : parent.Clipped(cuts[k]);
      for (const Piece* q : {&reused[k], &fresh[k]}) {
        ASSERT_EQ(q->poly.size(), one.poly.size()) << what;
        for (std::size_t i = 0; i < one.poly.size(); ++i) {
          EXPECT_TRUE(SameBits(q->poly.row(i).n, one.poly.row(i).n) &&
                      SameBits(q->poly.row(i).d, one.poly.row(i).d))
              << what;
        }
        ExpectSameBits(q->geometry, one.geometry, what);
      }
      ++(one.empty() ? empty : nonempty);
    }
  }
  EXPECT_GT(nonempty, 200);
  EXPECT_GT(empty, 100);
}

void ExpectSameBits(const Piece& a, const Piece& b, const std::string& what) {
  ASSERT_EQ(a.poly.size(), b.poly.size()) << what;
  for (std::size_t i = 0; i < b.poly.size(); ++i) {
    EXPECT_TRUE(SameBits(a.poly.row(i).n, b.poly.row(i).n) &&
                SameBits(a.poly.row(i).d, b.poly.row(i).d))
        << what;
  }
  ExpectSameBits(a.geometry, b.geometry, what);
}

// A slot of a reused buffer whose rows kept their storage (its geometry moved away, or empty)
// keeps that storage; only a slot whose rows have none (its piece moved away whole) takes the
// spare rows of a piece given back. On a thread of its own: its pool holds only this test's.
TEST(ClipEach, ASlotKeepsItsOwnRowsStorage) {
  std::thread([] {
    const Piece parent =
        Piece::FromPolytope(Polytope::FromAabb(Aabb::FromCorners(Vec3::Zero(), Vec3::Ones())));
    const std::vector<Halfspace> cuts = {{Vec3::UnitX(), 0.5}, {Vec3::UnitY(), 0.5}};
    std::vector<Piece> slots;
    parent.ClippedEach(cuts, slots);
    // Slot 0: the geometry taken, the rows' storage left (larger than a piece needs).
    const PolytopeGeometry taken_geometry = std::move(slots[0].geometry);
    slots[0].poly.Reserve(64);
    const Halfspace* own = slots[0].poly.rows().data();
    // Slot 1: the whole piece taken.
    const Piece taken = std::move(slots[1]);
    ASSERT_EQ(slots[1].poly.capacity(), 0u);
    Piece given_back = Piece::FromPolytope(
        Polytope::FromAabb(Aabb::FromCorners(Vec3::Constant(2), Vec3::Constant(3))));
    const Halfspace* spare = given_back.poly.rows().data();
    RecyclePieceStorage(std::move(given_back));
    parent.ClippedEach(cuts, slots);
    EXPECT_EQ(slots[0].poly.rows().data(), own);
    EXPECT_GE(slots[0].poly.capacity(), 64u);
    EXPECT_EQ(slots[1].poly.rows().data(), spare);
    for (std::size_t k = 0; k < cuts.size(); ++k)
      ExpectSameBits(slots[k], parent.Clipped(cuts[k]), "cut " + std::to_string(k));
  }).join();
}

// Pieces written into recycled storage (RecyclePieceStorage: the arrays of pieces the roadmap
// released, holding their old contents' sizes) against pieces allocated fresh: the reference
// runs on a thread of its own, whose pools nothing ever fills (Piece::Clipped into new pieces
// recycles nothing), so each of its arrays is a new allocation.
TEST(ClipEach, RecycledStorageSameBitsAsFresh) {
  struct Trial {
    Piece parent;
    std::vector<Halfspace> cuts;
  };
  Rng rng(31);
  std::vector<Trial> trials;
  for (int trial = 0; trial < 300; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    Trial t{Piece::FromPolytope(rp.poly), {}};
    t.cuts = RandomCuts(rng, t.parent.geometry);
    t.cuts.resize(rng.Below(static_cast<std::uint64_t>(t.cuts.size()) + 1));
    trials.push_back(std::move(t));
  }
  std::vector<std::vector<Piece>> reference(trials.size());
  std::vector<std::vector<PolytopeGeometry>> clips(trials.size());  // Clip's, before Compact.
  std::thread([&] {
    for (std::size_t i = 0; i < trials.size(); ++i) {
      const Piece& parent = trials[i].parent;
      const int row = static_cast<int>(parent.poly.size());
      for (const Halfspace& h : trials[i].cuts) {
        reference[i].push_back(parent.Clipped(h));
        clips[i].push_back(Clip(parent.geometry, parent.poly.rows(), h, row));
      }
    }
  }).join();
  // The renumbering path too (it appends vertices one by one): the same bits as the default.
  GeometryOptions renumber;
  renumber.always_renumber = true;

  std::vector<Piece> reused;
  int nonempty = 0, recycled = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const Trial& t = trials[i];
    // Kept pieces leave the buffer moved from; released ones (and pieces of other sizes) come
    // back as storage.
    for (Piece& q : reused)
      if (rng.Below(2) == 0) {
        RecyclePieceStorage(std::move(q));
        ++recycled;
      }
    for (int k = static_cast<int>(rng.Below(4)); k > 0; --k) {
      const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(40)));
      RecyclePieceStorage(Piece::FromPolytope(rp.poly));
      ++recycled;
    }
    t.parent.ClippedEach(t.cuts, reused);
    ASSERT_EQ(reused.size(), t.cuts.size());
    for (std::size_t k = 0; k < t.cuts.size(); ++k) {
      const std::string what = "trial " + std::to_string(i) + " cut " + std::to_string(k);
      ExpectSameBits(reused[k], reference[i][k], what);
      ExpectSameBits(t.parent.Clipped(t.cuts[k]), reference[i][k], what);
      const int row = static_cast<int>(t.parent.poly.size());
      ExpectSameBits(Clip(t.parent.geometry, t.parent.poly.rows(), t.cuts[k], row, renumber),
                     clips[i][k], what);
      nonempty += reference[i][k].empty() ? 0 : 1;
    }
  }
  EXPECT_GT(nonempty, 300);
  EXPECT_GT(recycled, 300);
}

}  // namespace
}  // namespace dfsr
