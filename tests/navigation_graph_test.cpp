// NavigationGraph's adjacency lists against a brute-force reference: the former RemoveVertex
// (scan each neighbour's list for the back edge, move the last entry into its place). The twin
// index must give the same lists in the same order (the door builder, the graph comparison, the
// roadmap writer and the determinism hash iterate them) on random insert/remove sequences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <random>
#include <vector>

#include "dfsr/roadmap/navigation_graph.hpp"

namespace dfsr {
namespace {

// The reference: lists of (other, width), the removal exactly as it was before the twin index.
struct ReferenceGraph {
  struct Entry {
    NodeId other;
    double width;
  };
  std::vector<std::vector<Entry>> adj;
  std::vector<bool> present;
  std::size_t edges = 0;

  void AddEdge(NodeId a, NodeId b, double width) {
    adj[static_cast<std::size_t>(a)].push_back({b, width});
    adj[static_cast<std::size_t>(b)].push_back({a, width});
    ++edges;
  }
  std::vector<Entry> RemoveVertex(NodeId id) {
    std::vector<Entry> former;
    for (const Entry& e : adj[static_cast<std::size_t>(id)]) {
      former.push_back(e);
      auto& back = adj[static_cast<std::size_t>(e.other)];
      for (std::size_t k = 0; k < back.size(); ++k) {
        if (back[k].other == id) {
          back[k] = back.back();
          back.pop_back();
          break;
        }
      }
      --edges;
    }
    adj[static_cast<std::size_t>(id)].clear();
    present[static_cast<std::size_t>(id)] = false;
    std::sort(former.begin(), former.end(),
              [](const Entry& x, const Entry& y) { return x.other < y.other; });
    return former;
  }
  bool Adjacent(NodeId a, NodeId b) const {
    for (const Entry& e : adj[static_cast<std::size_t>(a)])
      if (e.other == b) return true;
    return false;
  }
};

void ExpectSameLists(const NavigationGraph& g, const ReferenceGraph& ref) {
  ASSERT_EQ(g.edge_count(), ref.edges);
  for (std::size_t v = 0; v < ref.adj.size(); ++v) {
    const auto id = static_cast<NodeId>(v);
    ASSERT_EQ(g.HasVertex(id), ref.present[v]) << "vertex " << v;
    if (!ref.present[v]) continue;
    const auto n = g.Neighbors(id);
    ASSERT_EQ(n.size(), ref.adj[v].size()) << "vertex " << v;
    for (std::size_t k = 0; k < n.size(); ++k) {
      ASSERT_EQ(n[k].other, ref.adj[v][k].other) << "vertex " << v << " entry " << k;
      ASSERT_EQ(n[k].width, ref.adj[v][k].width) << "vertex " << v << " entry " << k;
    }
  }
}

TEST(NavigationGraphAdjacency, RandomInsertRemoveKeepsTheScanOrder) {
  constexpr int kVertices = 48;
  Hierarchy h;
  for (int i = 0; i < kVertices; ++i) {
    const Vec3 lo(static_cast<double>(i), 0.0, 0.0);
    h.AddRoot(Piece::FromPolytope(Polytope::FromAabb(Aabb::FromCorners(lo, lo + Vec3::Ones()))));
  }
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    NavigationGraph g;
    g.Reset(kVertices);
    ReferenceGraph ref;
    ref.adj.assign(kVertices, {});
    ref.present.assign(kVertices, false);
    std::uniform_int_distribution<int> vertex(0, kVertices - 1), op(0, 9);
    double width = 0.0;
    std::vector<GraphEdge> former_edges;
    std::size_t max_degree = 0;
    for (int step = 0; step < 3000; ++step) {
      const auto a = static_cast<NodeId>(vertex(rng));
      const auto i = static_cast<std::size_t>(a);
      const int what = op(rng);
      if (!ref.present[i]) {
        g.AddVertex(h, a);
        ref.present[i] = true;
      } else if (what < 2) {  // Remove (rarer than adding edges, so lists grow long).
        const bool with_edges = (what == 0);
        g.RemoveVertex(a, with_edges ? &former_edges : nullptr);
        const std::vector<ReferenceGraph::Entry> want = ref.RemoveVertex(a);
        if (with_edges) {  // The edges themselves, ascending by neighbour.
          ASSERT_EQ(former_edges.size(), want.size()) << "seed " << seed << " step " << step;
          for (std::size_t k = 0; k < want.size(); ++k) {
            EXPECT_EQ(former_edges[k].other, want[k].other);
            EXPECT_EQ(former_edges[k].width, want[k].width);
          }
        }
      } else {  // An edge to a present, not yet adjacent vertex (the graph stays simple).
        const auto b = static_cast<NodeId>(vertex(rng));
        if (b == a || !ref.present[static_cast<std::size_t>(b)] || ref.Adjacent(a, b)) continue;
        GraphEdge e;
        e.other = b;
        e.width = (width += 1.0);  // Tells the entries apart.
        g.AddEdge(a, e);
        ref.AddEdge(a, b, e.width);
        max_degree = std::max(max_degree, ref.adj[i].size());
      }
      ASSERT_NO_FATAL_FAILURE(ExpectSameLists(g, ref)) << "seed " << seed << " step " << step;
    }
    EXPECT_GE(max_degree, 8U) << "seed " << seed;  // Long lists: removal mid-list happens.
  }
}

}  // namespace
}  // namespace dfsr
