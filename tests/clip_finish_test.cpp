// A clip that knows every vertex of its result is used (no crossing merged, no face dropped)
// hands its arrays to the geometry without compacting and renumbering them. Against the
// reference that always renumbers (GeometryOptions::always_renumber): the same bits, for
// ClipEach, Clip and ComputeGeometry, on random polytopes and planes, degenerate ones
// included (through vertices, along an edge, on a face, just off a vertex, missing the
// polytope), and on geometries Finish would not make (an unused vertex, a repeated one). And
// against the polytope built from scratch with the cut as one more row, to within rounding.
// And the first-triangle bound that passes wide faces without measuring their area, against
// the reference that always measures it (GeometryOptions::always_twice_area). And the cuts
// settled by the box of the vertices alone, against the reference that measures every vertex
// (GeometryOptions::always_distance_pass). And a pinned
// hash of every bit the clip, Finish and Piece's compaction give on random polytopes, for
// rewrites of the one path that have no reference path to compare with.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "dfsr/geometry/polytope_geometry.hpp"
#include "dfsr/roadmap/piece.hpp"
#include "random_polytopes.hpp"
#include "support/same_bits.hpp"

namespace dfsr {
namespace {

using testing::ExpectSameBits;
using testing::SameBits;

Vec3 Vertex(const PolytopeGeometry& g, Rng& rng) {
  return g.vertices[rng.Below(static_cast<std::uint64_t>(g.vertices.size()))];
}

// Planes of every kind, each as a half-space to keep (n.x <= d).
std::vector<Halfspace> Cuts(Rng& rng, const PolytopeGeometry& g, std::span<const Halfspace> rows) {
  std::vector<Halfspace> cuts;
  for (int i = 0; i < 3; ++i) {  // Generic, near the centroid.
    const Vec3 n = testing::RandomUnit(rng);
    cuts.push_back({n, n.dot(g.centroid) + rng.Uniform(-0.8, 0.8) * g.radius});
  }
  for (int i = 0; i < 2; ++i) {  // Through a vertex.
    const Vec3 n = testing::RandomUnit(rng);
    cuts.push_back({n, n.dot(Vertex(g, rng))});
  }
  // Through two vertices of a face loop (along an edge, or a diagonal), and through three.
  const PolytopeFace& f = g.faces[rng.Below(static_cast<std::uint64_t>(g.faces.size()))];
  const auto loop = g.Loop(f);
  const Vec3 a = g.vertices[static_cast<std::size_t>(loop[0])];
  const Vec3 b = g.vertices[static_cast<std::size_t>(loop[1])];
  const Vec3 c = g.vertices[static_cast<std::size_t>(loop[2])];
  Vec3 n = (b - a).cross(testing::RandomUnit(rng)).normalized();
  cuts.push_back({n, n.dot(a)});
  cuts.push_back({-n, -n.dot(b)});
  n = (c - a).cross(testing::RandomUnit(rng)).normalized();
  cuts.push_back({n, n.dot(c)});
  n = (b - a).cross(c - a).normalized();  // A face's plane through its vertices, both sides.
  cuts.push_back({n, n.dot(a)});
  cuts.push_back({-n, -n.dot(a)});
  const Halfspace& r = rows[static_cast<std::size_t>(f.row)];  // The face's own row.
  cuts.push_back(r);
  cuts.push_back(r.Flipped());
  for (double off : {1e-11, -1e-11, 5e-10, -5e-10}) {  // Just off a vertex: merges, slivers.
    const Vec3 m = testing::RandomUnit(rng);
    cuts.push_back({m, m.dot(Vertex(g, rng)) + off});
  }
  // Off by a sliver of the whole, on either side.
  const Vec3 m = testing::RandomUnit(rng);
  double lo = 1e300, hi = -1e300;
  for (const Vec3& v : g.vertices) {
    lo = std::min(lo, m.dot(v));
    hi = std::max(hi, m.dot(v));
  }
  cuts.push_back({m, lo + 1e-9});
  cuts.push_back({m, hi - 1e-9});
  cuts.push_back({m, hi + 1.0});  // Misses: unchanged.
  cuts.push_back({m, lo - 1.0});  // Removes everything: empty.
  return cuts;
}

// One trial of a comparison of ClipEach with a reference path: a random polytope, its
// geometry `g`, the geometry given to the clips (`given`: g, or g with a wrong box), the cuts
// and both paths' pieces.
struct ClipTrial {
  int trial;
  const Polytope& p;
  const PolytopeGeometry& g;
  const PolytopeGeometry& given;
  const std::vector<Halfspace>& cuts;
  int row;
  const std::vector<PolytopeGeometry>& fast;       // ClipEach with the default options.
  const std::vector<PolytopeGeometry>& reference;  // ClipEach with `reference`.
  std::string What(std::size_t k) const {
    return "trial " + std::to_string(trial) + " cut " + std::to_string(k);
  }
};

// The set-up the reference comparisons share: `trials` random polytopes (up to 29 rows, made
// irredundant), each cut by Cuts plus more_cuts(rng, g, rows), clipped by ClipEach with the
// default options and with `reference`; with `wrong_box`, every fourth trial's geometry is
// given with a box that is not its vertices' (a bound must come from the vertices
// themselves). check(const ClipTrial&) compares.
template <class MoreCuts, class Check>
void ForEachClipTrial(std::uint64_t seed, int trials, const GeometryOptions& reference,
                      bool wrong_box, MoreCuts more_cuts, Check check) {
  Rng rng(seed);
  std::vector<PolytopeGeometry> fast, slow;
  for (int trial = 0; trial < trials; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    const Polytope p = RemoveRedundantRows(rp.poly);
    const PolytopeGeometry g = ComputeGeometry(p);
    ASSERT_FALSE(g.empty());
    std::vector<Halfspace> cuts = Cuts(rng, g, p.rows());
    const std::vector<Halfspace> more = more_cuts(rng, g, p.rows());
    cuts.insert(cuts.end(), more.begin(), more.end());
    const int row = static_cast<int>(p.size());
    PolytopeGeometry given = g;
    if (wrong_box && trial % 4 == 0) given.aabb = Aabb::Centered(g.centroid, Vec3::Constant(1e-6));
    ClipEach(given, p.rows(), cuts, row, fast);
    ClipEach(given, p.rows(), cuts, row, slow, reference);
    ASSERT_EQ(fast.size(), cuts.size());
    ASSERT_EQ(slow.size(), cuts.size());
    check(ClipTrial{trial, p, g, given, cuts, row, fast, slow});
  }
}

std::vector<Halfspace> NoMoreCuts(Rng&, const PolytopeGeometry&, std::span<const Halfspace>) {
  return {};
}

TEST(ClipFinish, SameBitsAsRenumbering) {
  GeometryOptions scan;
  scan.always_renumber = true;
  int cut = 0, empty = 0, unchanged = 0;
  ForEachClipTrial(20, 500, scan, false, NoMoreCuts, [&](const ClipTrial& t) {
    ExpectSameBits(t.g, ComputeGeometry(t.p, scan), "trial " + std::to_string(t.trial));
    for (std::size_t k = 0; k < t.cuts.size(); ++k) {
      const std::string what = t.What(k);
      const PolytopeGeometry& walked = t.fast[k];
      ExpectSameBits(walked, t.reference[k], what);
      if (k % 4 == 0) ExpectSameBits(Clip(t.g, t.p.rows(), t.cuts[k], t.row), t.reference[k], what);
      if (walked.empty()) {
        ++empty;
        continue;
      }
      if (walked.faces.back().row != t.row)
        ++unchanged;
      else
        ++cut;
      // From scratch: the rows and the cut, enumerated anew (the same solid, to rounding).
      Polytope q = t.p;
      q.AddUnitRow(t.cuts[k]);
      const PolytopeGeometry fresh = ComputeGeometry(q);
      EXPECT_NEAR(walked.volume, fresh.volume, 1e-9 * (1.0 + fresh.volume)) << what;
      if (fresh.volume > 1e-6) {
        EXPECT_LT((walked.centroid - fresh.centroid).norm(), 1e-7) << what;
      }
    }
  });
  EXPECT_GT(cut, 5000);
  EXPECT_GT(empty, 1000);
  EXPECT_GT(unchanged, 1000);
}

// Cuts that leave thin faces near the area bound: a slab of width w under a face (its side
// faces are strips w wide), and a plane through a face's vertex tilted off the face by a small
// angle (thin wedges).
std::vector<Halfspace> ThinCuts(Rng& rng, const PolytopeGeometry& g,
                                std::span<const Halfspace> rows) {
  std::vector<Halfspace> cuts;
  const PolytopeFace& f = g.faces[rng.Below(static_cast<std::uint64_t>(g.faces.size()))];
  const Halfspace& r = rows[static_cast<std::size_t>(f.row)];
  for (double w : {5e-10, 1e-9, 1.5e-9, 2e-9, 3e-9, 5e-9, 1e-8, 1e-6, 1e-4})
    cuts.push_back({-r.n, -r.d + w});
  const Vec3 a = g.vertices[static_cast<std::size_t>(g.Loop(f)[0])];
  for (double angle : {1e-10, 1e-9, 3e-9, 1e-8, 1e-6, 1e-3}) {
    const Vec3 n =
        (r.n + angle * r.n.unitOrthogonal().cross(testing::RandomUnit(rng))).normalized();
    cuts.push_back({-n, -n.dot(a)});
  }
  return cuts;
}

TEST(ClipFinish, FirstTriangleSameVerdictsAsTwiceArea) {
  GeometryOptions measure;
  measure.always_twice_area = true;
  int cut = 0, empty = 0;
  ForEachClipTrial(22, 400, measure, true, ThinCuts, [&](const ClipTrial& t) {
    for (std::size_t k = 0; k < t.cuts.size(); ++k) {
      const std::string what = t.What(k);
      ExpectSameBits(t.fast[k], t.reference[k], what);
      if (k % 4 == 0)
        ExpectSameBits(Clip(t.given, t.p.rows(), t.cuts[k], t.row), t.reference[k], what);
      ++(t.fast[k].empty() ? empty : cut);
    }
  });
  EXPECT_GT(cut, 5000);
  EXPECT_GT(empty, 1000);
}

// Planes at the edge of what the box of the vertices settles: through the box's extreme
// corner along a random normal, and at the vertices' own extreme, offset by the plane
// tolerance and by a few ulp to a micrometre either side.
std::vector<Halfspace> BoxEdgeCuts(Rng& rng, const PolytopeGeometry& g, double tol) {
  std::vector<Halfspace> cuts;
  Aabb box;
  for (const Vec3& v : g.vertices) box.Extend(v);
  for (int i = 0; i < 2; ++i) {
    const Vec3 n = testing::RandomUnit(rng);
    double box_lo = 0.0, box_hi = 0.0, lo = 1e300, hi = -1e300;
    for (int a = 0; a < 3; ++a) {
      box_lo += std::min(n[a] * box.lo[a], n[a] * box.hi[a]);
      box_hi += std::max(n[a] * box.lo[a], n[a] * box.hi[a]);
    }
    for (const Vec3& v : g.vertices) {
      lo = std::min(lo, n.dot(v));
      hi = std::max(hi, n.dot(v));
    }
    for (double base : {box_lo, box_hi, lo, hi})
      for (double off : {0.0, 1e-15, -1e-15, 1e-13, -1e-13, 1e-11, -1e-11, 1e-6, -1e-6}) {
        cuts.push_back({n, base - tol + off});  // All beyond, or just not.
        cuts.push_back({n, base + tol + off});  // None beyond, or just one.
      }
  }
  return cuts;
}

TEST(ClipFinish, BoxSettledSameVerdictsAsDistancePass) {
  GeometryOptions pass;
  pass.always_distance_pass = true;
  const auto edge_cuts = [&](Rng& rng, const PolytopeGeometry& g, std::span<const Halfspace>) {
    return BoxEdgeCuts(rng, g, pass.plane_tol);
  };
  int cut = 0, empty = 0, unchanged = 0;
  ForEachClipTrial(23, 400, pass, true, edge_cuts, [&](const ClipTrial& t) {
    for (std::size_t k = 0; k < t.cuts.size(); ++k) {
      const std::string what = t.What(k);
      ExpectSameBits(t.fast[k], t.reference[k], what);
      if (k % 4 == 0)
        ExpectSameBits(Clip(t.given, t.cuts[k], t.row), Clip(t.given, t.cuts[k], t.row, pass),
                       what);
      if (t.fast[k].empty())
        ++empty;
      else
        ++(t.fast[k].faces.back().row == t.row ? cut : unchanged);
    }
  });
  EXPECT_GT(cut, 5000);
  EXPECT_GT(empty, 5000);
  EXPECT_GT(unchanged, 5000);
}

// FNV-1a over the bits of geometries and pieces.
class BitsHash {
 public:
  void Add(std::uint64_t x) {
    for (int i = 0; i < 8; ++i) {
      h_ ^= (x >> (8 * i)) & 0xff;
      h_ *= 1099511628211ull;
    }
  }
  void Add(double d) { Add(std::bit_cast<std::uint64_t>(d)); }
  void Add(const Vec3& v) {
    Add(v.x());
    Add(v.y());
    Add(v.z());
  }
  void Add(const PolytopeGeometry& g) {
    Add(static_cast<std::uint64_t>(g.vertices.size()));
    for (const Vec3& v : g.vertices) Add(v);
    Add(static_cast<std::uint64_t>(g.faces.size()));
    for (const PolytopeFace& f : g.faces) {
      Add(static_cast<std::uint64_t>(f.row));
      Add(static_cast<std::uint64_t>(f.first));
      Add(static_cast<std::uint64_t>(f.count));
    }
    for (int i : g.loops) Add(static_cast<std::uint64_t>(i));
    if (!g.empty()) {
      Add(g.aabb.lo);
      Add(g.aabb.hi);
    }
    Add(g.volume);
    Add(g.centroid);
    Add(g.radius);
  }
  void Add(const Piece& p) {
    Add(p.geometry);
    for (const Halfspace& r : p.poly.rows()) {
      Add(r.n);
      Add(r.d);
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

// Every bit of ComputeGeometry, ClipEach, Clip (with and without the rows), Piece::FromPolytope,
// Piece::ClippedEach and Piece::Clipped on random polytopes and every kind of cut above,
// hashed. The pinned value is what the code gave before its rewrites through raw buffers
// (session 22, from main at 8f6c3b4, GCC 12): a change of any result in any bit fails here.
// Clang 14 (the sanitizer trees) gives other last bits on these random cuts (the roadmaps of
// the Determinism tests agree): its value is pinned from this code (728a39c's CI), not
// checked against 8f6c3b4.
TEST(ClipFinish, PinnedBits) {
  Rng rng(2212);
  BitsHash hash;
  std::vector<PolytopeGeometry> out;
  std::vector<Piece> pieces;
  int clipped = 0;
  for (int trial = 0; trial < 800; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    hash.Add(ComputeGeometry(rp.poly));
    const Piece piece = Piece::FromPolytope(rp.poly);
    hash.Add(piece);
    ASSERT_FALSE(piece.empty());
    const Polytope& p = piece.poly;
    const PolytopeGeometry& g = piece.geometry;
    std::vector<Halfspace> cuts = Cuts(rng, g, p.rows());
    const std::vector<Halfspace> thin = ThinCuts(rng, g, p.rows());
    cuts.insert(cuts.end(), thin.begin(), thin.end());
    const int row = static_cast<int>(p.size());
    ClipEach(g, p.rows(), cuts, row, out);
    for (const PolytopeGeometry& x : out) {
      hash.Add(x);
      clipped += !x.empty() && x.faces.back().row == row ? 1 : 0;
    }
    for (std::size_t k = 0; k < cuts.size(); k += 3) {
      hash.Add(Clip(g, p.rows(), cuts[k], row));
      hash.Add(Clip(g, cuts[k], row));  // Planes fitted through the loops.
    }
    piece.ClippedEach(cuts, pieces);
    for (const Piece& x : pieces) hash.Add(x);
    for (std::size_t k = 0; k < cuts.size(); k += 5) hash.Add(piece.Clipped(cuts[k]));
    Polytope q = p;  // Two more rows, enumerated from the start box.
    q.AddUnitRow(cuts[0]);
    q.AddUnitRow(cuts[4]);
    hash.Add(ComputeGeometry(q));
  }
  EXPECT_GT(clipped, 10000);
#if defined(__clang__)
  constexpr std::uint64_t kPinned = 0x53fc98a1b1e2b00eull;
#else
  constexpr std::uint64_t kPinned = 0x9a49937f4dd31751ull;
#endif
  EXPECT_EQ(hash.value(), kPinned) << std::hex << hash.value();
}

// A geometry that is not one Finish makes (a vertex no face uses, a loop repeating a vertex):
// the clip sees it and renumbers.
TEST(ClipFinish, IrregularInputSameBitsAsRenumbering) {
  Rng rng(21);
  GeometryOptions scan;
  scan.always_renumber = true;
  std::vector<PolytopeGeometry> walked, scanned;
  for (int trial = 0; trial < 100; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(20)));
    const Polytope p = RemoveRedundantRows(rp.poly);
    PolytopeGeometry g = ComputeGeometry(p);
    if (trial % 2 == 0) {
      g.vertices.push_back(g.centroid);  // Used by no face.
    } else {
      // Face 0's first vertex twice in a row.
      const PolytopeFace f0 = g.faces[0];
      g.loops.insert(g.loops.begin() + f0.first, g.loops[static_cast<std::size_t>(f0.first)]);
      ++g.faces[0].count;
      for (std::size_t f = 1; f < g.faces.size(); ++f) ++g.faces[f].first;
    }
    const std::vector<Halfspace> cuts = Cuts(rng, ComputeGeometry(p), p.rows());
    const int row = static_cast<int>(p.size());
    ClipEach(g, p.rows(), cuts, row, walked);
    ClipEach(g, p.rows(), cuts, row, scanned, scan);
    for (std::size_t k = 0; k < cuts.size(); ++k)
      ExpectSameBits(walked[k], scanned[k],
                     "trial " + std::to_string(trial) + " cut " + std::to_string(k));
  }
}

}  // namespace
}  // namespace dfsr
