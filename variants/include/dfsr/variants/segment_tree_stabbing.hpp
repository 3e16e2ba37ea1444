// Stabbing index "segment_tree": the paper's multi-level segment tree over 3-D boxes. A segment
// tree on x whose canonical nodes hold a segment tree on y whose canonical nodes hold a centred
// interval tree on z: O(n log^2 n) storage, O(log^3 n + k) point query. Closed intervals are
// exact: the trees are built over the 2m+1 elementary slots of m sorted endpoints (each
// endpoint and each open gap between endpoints is a slot), so no tolerance is involved.
#pragma once

#include <vector>

#include "dfsr/roadmap/stabbing_index.hpp"

namespace dfsr::variants {

class SegmentTreeStabbing final : public StabbingIndex {
 public:
  /// `leaf`: a y- or z-structure over at most this many boxes is a flat bucket scanned exactly.
  explicit SegmentTreeStabbing(int leaf = 8);

 protected:
  void DoBuild(std::span<const Aabb> boxes) override;
  void DoQueryPoint(const Vec3& p, std::vector<int>& out) const override;
  /// Not a stabbing query: boxes whose x-interval contains q.lo.x (the x-tree's canonical
  /// sets on that path) plus boxes with lo.x in (q.lo.x, q.hi.x] (a sorted array), each
  /// re-tested with Aabb::Overlaps. O(log n + k_x), k_x = boxes meeting q's x-slab.
  void DoQueryBox(const Aabb& q, std::vector<int>& out) const override;

 private:
  /// Segment tree over the elementary slots of sorted endpoints coords_[coord, coord + m).
  struct SlotTree {
    int coord = 0, m = 0;
    int Slots() const { return 2 * m + 1; }
  };
  struct Range {
    int begin = 0, end = 0;
  };
  /// y-structure of one x-node: a slot tree whose node i owns z-structure y_child_[child + i],
  /// or (m == 0) a bucket of ids.
  struct YLevel {
    SlotTree tree;
    int child = 0;
    Range bucket;
  };
  /// Centred interval-tree node on z (or a bucket when left == right == -1 and bucket is set).
  struct ZNode {
    double centre = 0.0;
    Range entries;  ///< Same range in z_by_lo_ (lo ascending) and z_by_hi_ (hi descending).
    int left = -1, right = -1;
    bool bucket = false;
  };
  struct Entry {
    double key;
    int id;
  };

  SlotTree MakeSlotTree(int axis, const std::vector<int>& ids);
  int Slot(const SlotTree& t, double v) const;
  /// Canonical sets of a slot tree over `ids` on `axis`, as CSR offsets and ids.
  void Decompose(const SlotTree& t, int axis, const std::vector<int>& ids,
                 std::vector<int>& offsets, std::vector<int>& set_ids) const;
  int BuildY(const std::vector<int>& ids);
  int BuildZ(std::vector<int> ids);
  void QueryY(int y, const Vec3& p, std::vector<int>& out) const;
  void QueryZ(int z, const Vec3& p, std::vector<int>& out) const;

  int leaf_;
  std::vector<Aabb> boxes_;
  std::vector<double> coords_;
  SlotTree x_tree_;
  std::vector<int> x_offsets_, x_ids_;  ///< Canonical sets of the x-tree (CSR by node).
  std::vector<int> x_child_;            ///< YLevel per x-node, or -1.
  std::vector<YLevel> y_levels_;
  std::vector<int> y_child_;  ///< ZNode root per y-node, or -1.
  std::vector<ZNode> z_nodes_;
  std::vector<Entry> z_by_lo_, z_by_hi_;
  std::vector<int> bucket_ids_;
  std::vector<int> by_lo_x_;  ///< Ids sorted by lo.x, for box queries.
};

}  // namespace dfsr::variants
