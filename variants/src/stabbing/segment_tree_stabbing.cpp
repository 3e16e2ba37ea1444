#include "dfsr/variants/segment_tree_stabbing.hpp"

#include <algorithm>
#include <string>

namespace dfsr::variants {
namespace {

/// Calls f(node) for the canonical nodes of slots [l, r] in a bottom-up segment tree of n
/// leaves (leaf s is node n + s). Works for any n, and the nodes are disjoint, so a leaf's
/// path to the root meets exactly one of them iff the leaf lies in [l, r].
template <class F>
void ForEachCanonical(int n, int l, int r, F&& f) {
  for (l += n, r += n + 1; l < r; l >>= 1, r >>= 1) {
    if (l & 1) f(l++);
    if (r & 1) f(--r);
  }
}

}  // namespace

SegmentTreeStabbing::SegmentTreeStabbing(int leaf) : leaf_(leaf) {
  if (leaf_ < 1) throw Error("segment_tree: leaf must be at least 1");
}

SegmentTreeStabbing::SlotTree SegmentTreeStabbing::MakeSlotTree(int axis,
                                                                const std::vector<int>& ids) {
  SlotTree t;
  t.coord = static_cast<int>(coords_.size());
  for (int id : ids) {
    coords_.push_back(boxes_[id].lo[axis]);
    coords_.push_back(boxes_[id].hi[axis]);
  }
  const auto first = coords_.begin() + t.coord;
  std::sort(first, coords_.end());
  coords_.erase(std::unique(first, coords_.end()), coords_.end());
  t.m = static_cast<int>(coords_.size()) - t.coord;
  return t;
}

int SegmentTreeStabbing::Slot(const SlotTree& t, double v) const {
  const double* b = coords_.data() + t.coord;
  const int i = static_cast<int>(std::lower_bound(b, b + t.m, v) - b);
  return (i < t.m && b[i] == v) ? 2 * i + 1 : 2 * i;
}

void SegmentTreeStabbing::Decompose(const SlotTree& t, int axis, const std::vector<int>& ids,
                                    std::vector<int>& offsets, std::vector<int>& set_ids) const {
  const int n = t.Slots();
  offsets.assign(2 * static_cast<std::size_t>(n) + 1, 0);
  for (int id : ids)
    ForEachCanonical(n, Slot(t, boxes_[id].lo[axis]), Slot(t, boxes_[id].hi[axis]),
                     [&](int node) { ++offsets[node + 1]; });
  for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  set_ids.resize(offsets.back());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int id : ids)
    ForEachCanonical(n, Slot(t, boxes_[id].lo[axis]), Slot(t, boxes_[id].hi[axis]),
                     [&](int node) { set_ids[fill[node]++] = id; });
}

void SegmentTreeStabbing::DoBuild(std::span<const Aabb> boxes) {
  boxes_.assign(boxes.begin(), boxes.end());
  coords_.clear();
  y_levels_.clear();
  y_child_.clear();
  z_nodes_.clear();
  z_by_lo_.clear();
  z_by_hi_.clear();
  bucket_ids_.clear();
  std::vector<int> all(boxes_.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);

  by_lo_x_ = all;
  std::sort(by_lo_x_.begin(), by_lo_x_.end(),
            [&](int a, int b) { return boxes_[a].lo.x() < boxes_[b].lo.x(); });

  x_tree_ = MakeSlotTree(0, all);
  Decompose(x_tree_, 0, all, x_offsets_, x_ids_);
  x_child_.assign(x_offsets_.size() - 1, -1);
  std::vector<int> set;
  for (std::size_t node = 0; node + 1 < x_offsets_.size(); ++node) {
    if (x_offsets_[node] == x_offsets_[node + 1]) continue;
    set.assign(x_ids_.begin() + x_offsets_[node], x_ids_.begin() + x_offsets_[node + 1]);
    x_child_[node] = BuildY(set);
  }
}

int SegmentTreeStabbing::BuildY(const std::vector<int>& ids) {
  YLevel y;
  if (static_cast<int>(ids.size()) <= leaf_) {
    y.bucket.begin = static_cast<int>(bucket_ids_.size());
    bucket_ids_.insert(bucket_ids_.end(), ids.begin(), ids.end());
    y.bucket.end = static_cast<int>(bucket_ids_.size());
  } else {
    y.tree = MakeSlotTree(1, ids);
    std::vector<int> offsets, set_ids;
    Decompose(y.tree, 1, ids, offsets, set_ids);
    y.child = static_cast<int>(y_child_.size());
    y_child_.resize(y_child_.size() + offsets.size() - 1, -1);
    for (std::size_t node = 0; node + 1 < offsets.size(); ++node)
      if (offsets[node] != offsets[node + 1])
        y_child_[y.child + node] = BuildZ(
            std::vector<int>(set_ids.begin() + offsets[node], set_ids.begin() + offsets[node + 1]));
  }
  y_levels_.push_back(y);
  return static_cast<int>(y_levels_.size()) - 1;
}

int SegmentTreeStabbing::BuildZ(std::vector<int> ids) {
  const int index = static_cast<int>(z_nodes_.size());
  z_nodes_.emplace_back();
  ZNode node;
  if (static_cast<int>(ids.size()) <= leaf_) {
    node.bucket = true;
    node.entries.begin = static_cast<int>(bucket_ids_.size());
    bucket_ids_.insert(bucket_ids_.end(), ids.begin(), ids.end());
    node.entries.end = static_cast<int>(bucket_ids_.size());
    z_nodes_[index] = node;
    return index;
  }
  // The median endpoint: at most half the intervals lie wholly on either side, and the
  // interval it came from contains it, so both sides shrink.
  std::vector<double> ends;
  ends.reserve(2 * ids.size());
  for (int id : ids) {
    ends.push_back(boxes_[id].lo.z());
    ends.push_back(boxes_[id].hi.z());
  }
  std::nth_element(ends.begin(), ends.begin() + static_cast<std::ptrdiff_t>(ids.size()),
                   ends.end());
  node.centre = ends[ids.size()];
  std::vector<int> left, right, mid;
  for (int id : ids) {
    if (boxes_[id].hi.z() < node.centre)
      left.push_back(id);
    else if (boxes_[id].lo.z() > node.centre)
      right.push_back(id);
    else
      mid.push_back(id);
  }
  node.entries.begin = static_cast<int>(z_by_lo_.size());
  for (int id : mid) {
    z_by_lo_.push_back({boxes_[id].lo.z(), id});
    z_by_hi_.push_back({boxes_[id].hi.z(), id});
  }
  node.entries.end = static_cast<int>(z_by_lo_.size());
  std::sort(z_by_lo_.begin() + node.entries.begin, z_by_lo_.end(),
            [](const Entry& a, const Entry& b) { return a.key < b.key; });
  std::sort(z_by_hi_.begin() + node.entries.begin, z_by_hi_.end(),
            [](const Entry& a, const Entry& b) { return a.key > b.key; });
  ids = {};  // Free before recursing.
  if (!left.empty()) node.left = BuildZ(std::move(left));
  if (!right.empty()) node.right = BuildZ(std::move(right));
  z_nodes_[index] = node;
  return index;
}

void SegmentTreeStabbing::DoQueryPoint(const Vec3& p, std::vector<int>& out) const {
  if (boxes_.empty()) return;
  const int n = x_tree_.Slots();
  for (int node = Slot(x_tree_, p.x()) + n; node >= 1; node >>= 1)
    if (x_child_[node] >= 0) QueryY(x_child_[node], p, out);
}

void SegmentTreeStabbing::QueryY(int y, const Vec3& p, std::vector<int>& out) const {
  const YLevel& level = y_levels_[y];
  if (level.tree.m == 0) {
    for (int i = level.bucket.begin; i < level.bucket.end; ++i)
      if (boxes_[bucket_ids_[i]].Contains(p)) out.push_back(bucket_ids_[i]);
    return;
  }
  const int n = level.tree.Slots();
  for (int node = Slot(level.tree, p.y()) + n; node >= 1; node >>= 1)
    if (y_child_[level.child + node] >= 0) QueryZ(y_child_[level.child + node], p, out);
}

void SegmentTreeStabbing::QueryZ(int z, const Vec3& p, std::vector<int>& out) const {
  const double q = p.z();
  while (z >= 0) {
    const ZNode& node = z_nodes_[z];
    if (node.bucket) {
      for (int i = node.entries.begin; i < node.entries.end; ++i)
        if (boxes_[bucket_ids_[i]].Contains(p)) out.push_back(bucket_ids_[i]);
      return;
    }
    // x and y hold by construction; only z is tested here, exactly.
    if (q < node.centre) {
      for (int i = node.entries.begin; i < node.entries.end && z_by_lo_[i].key <= q; ++i)
        out.push_back(z_by_lo_[i].id);
      z = node.left;
    } else if (q > node.centre) {
      for (int i = node.entries.begin; i < node.entries.end && z_by_hi_[i].key >= q; ++i)
        out.push_back(z_by_hi_[i].id);
      z = node.right;
    } else {
      for (int i = node.entries.begin; i < node.entries.end; ++i) out.push_back(z_by_lo_[i].id);
      return;
    }
  }
}

void SegmentTreeStabbing::DoQueryBox(const Aabb& q, std::vector<int>& out) const {
  if (boxes_.empty()) return;
  // Boxes whose x-interval contains q.lo.x: the canonical sets on that slot's path.
  const int n = x_tree_.Slots();
  for (int node = Slot(x_tree_, q.lo.x()) + n; node >= 1; node >>= 1)
    for (int i = x_offsets_[node]; i < x_offsets_[node + 1]; ++i)
      if (boxes_[x_ids_[i]].Overlaps(q)) out.push_back(x_ids_[i]);
  // Boxes starting in (q.lo.x, q.hi.x]: disjoint from the above, so no duplicates.
  const auto key = [&](double v, int id) { return v < boxes_[id].lo.x(); };
  auto it = std::upper_bound(by_lo_x_.begin(), by_lo_x_.end(), q.lo.x(), key);
  const auto end = std::upper_bound(it, by_lo_x_.end(), q.hi.x(), key);
  for (; it != end; ++it)
    if (boxes_[*it].Overlaps(q)) out.push_back(*it);
}

}  // namespace dfsr::variants
