// Hierarchy's node recycling and revival, which keep no search and no temporary: a recycled
// id holds a Node{}'s values (Allocate resets its NodeFields whole), and Revive takes a leaf
// deleted in this event out of the freed list by its slot (a hole ReleaseFreed skips), so the
// revived node stays and only the others are recycled, smallest first.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/roadmap/hierarchy.hpp"

namespace dfsr {
namespace {

Piece Box(double x) {
  return Piece::FromPolytope(
      Polytope::FromAabb(Aabb::FromCorners(Vec3(x, 0, 0), Vec3(x + 1, 1, 1))));
}

Halfspace Cut(double d) { return {Vec3::UnitX(), d}; }

// Every field a fresh node has, as a recycled one must have it (the piece as given).
void ExpectFreshChild(const Hierarchy& h, NodeId id, NodeId parent, int face, double depth) {
  const Node& n = h[id];
  const Node fresh{};
  EXPECT_EQ(n.parent, parent);
  EXPECT_EQ(n.root, h[parent].root);
  EXPECT_EQ(n.state, fresh.state);
  EXPECT_EQ(n.cut_by, fresh.cut_by);
  EXPECT_EQ(n.cut_slot, fresh.cut_slot);
  EXPECT_EQ(n.face, face);
  EXPECT_EQ(n.depth, h[parent].depth + 1);
  ASSERT_TRUE(n.centroid_depth.has_value());
  EXPECT_EQ(std::bit_cast<std::uint64_t>(*n.centroid_depth), std::bit_cast<std::uint64_t>(depth));
  EXPECT_TRUE(n.alive);
  EXPECT_TRUE(n.readable);
  EXPECT_TRUE(n.children.empty());
}

// ResetKeepingStorage: every field back to NodeFields{}'s default, no children, and the
// children's storage (and the piece) kept.
TEST(Hierarchy, ResetKeepingStorageRestoresTheDefaultsAndKeepsTheArrays) {
  Node n;
  n.parent = 4;
  n.root = 2;
  n.state = NodeState::kDecomposed;
  n.cut_by = 3;
  n.cut_slot = 7;
  n.face = 5;
  n.cut = Cut(2.5);
  n.cut.n = Vec3::UnitZ();
  n.depth = 9;
  n.centroid_depth = 0.75;
  n.alive = true;
  n.readable = true;
  n.piece = Box(1);
  n.children.assign(40, 1);
  const NodeId* storage = n.children.data();
  const std::size_t capacity = n.children.capacity();
  n.ResetKeepingStorage();
  const NodeFields fresh{};
  EXPECT_EQ(n.parent, fresh.parent);
  EXPECT_EQ(n.root, fresh.root);
  EXPECT_EQ(n.state, fresh.state);
  EXPECT_EQ(n.cut_by, fresh.cut_by);
  EXPECT_EQ(n.cut_slot, fresh.cut_slot);
  EXPECT_EQ(n.face, fresh.face);
  EXPECT_EQ(n.cut.n, fresh.cut.n);
  EXPECT_EQ(n.cut.d, fresh.cut.d);
  EXPECT_EQ(n.depth, fresh.depth);
  EXPECT_EQ(n.centroid_depth, fresh.centroid_depth);
  EXPECT_EQ(n.alive, fresh.alive);
  EXPECT_EQ(n.readable, fresh.readable);
  EXPECT_TRUE(n.children.empty());
  EXPECT_EQ(n.children.data(), storage);
  EXPECT_EQ(n.children.capacity(), capacity);
  EXPECT_EQ(n.piece.poly, Box(1).poly);  // Left as it is.
}

TEST(Hierarchy, RecycledNodesAreFreshAndRevivedOnesStay) {
  Hierarchy h;
  const NodeId root = h.AddRoot(Box(0));
  std::vector<NodeId> kids;
  for (int k = 0; k < 4; ++k) kids.push_back(h.AddChild(root, Box(k), k, Cut(k), 0.5 + k));
  // A grandchild, so that a recycled id had children (and a decomposed state) before.
  Node& mid = h[kids[1]];
  mid.state = NodeState::kDecomposed;
  mid.cut_by = 3;
  mid.cut_slot = 7;
  const NodeId grand = h.AddChild(kids[1], Box(9), 5, Cut(9), 2.0);
  EXPECT_EQ(h.alive_count(), 6u);

  std::vector<NodeId> removed;
  h.DeleteDescendants(root, removed, [](NodeId) {});
  EXPECT_EQ(h.alive_count(), 1u);
  EXPECT_THROW(h.Revive(root), Error);     // Alive: not deleted.
  EXPECT_THROW(h.Revive(grand), Error);    // Its parent is not alive.
  EXPECT_THROW(h.Revive(kids[1]), Error);  // Decomposed, not a leaf.
  h.Revive(kids[2]);
  EXPECT_THROW(h.Revive(kids[2]), Error);  // Alive again.
  // Deleted once more and revived again: its latest entry is the one taken out.
  h.Revive(kids[0]);
  h.DeleteDescendants(root, removed, [](NodeId) {});
  EXPECT_FALSE(h[kids[0]].alive);
  h.Revive(kids[0]);
  EXPECT_EQ(h.alive_count(), 2u);  // root and kids[0] (kids[2] was deleted again too).
  EXPECT_FALSE(h[kids[2]].alive);

  h.ReleaseFreed();
  EXPECT_TRUE(h.Readable(kids[0]));
  EXPECT_FALSE(h.Readable(kids[2]));
  EXPECT_EQ(h[kids[0]].parent, root);
  // Freed ids come back smallest first; none is kids[0], which is alive.
  std::vector<NodeId> freed = {kids[1], kids[2], kids[3], grand};
  std::sort(freed.begin(), freed.end());
  for (std::size_t i = 0; i < freed.size(); ++i) {
    const NodeId id = h.AddChild(kids[0], Box(20 + i), 1, Cut(20), 1.25);
    EXPECT_EQ(id, freed[i]);
    ExpectFreshChild(h, id, kids[0], 1, 1.25);
  }
  EXPECT_EQ(h.capacity(), 6u);  // No new slot while ids were free.
  const NodeId fresh = h.AddChild(kids[0], Box(30), 2, Cut(30), 3.0);
  EXPECT_EQ(fresh, 6);
  ExpectFreshChild(h, fresh, kids[0], 2, 3.0);
  // Not deleted in this event: not pending.
  std::vector<NodeId> more;
  h.DeleteDescendants(kids[0], more, [](NodeId) {});
  h.ReleaseFreed();
  EXPECT_THROW(h.Revive(fresh), Error);
}

}  // namespace
}  // namespace dfsr
