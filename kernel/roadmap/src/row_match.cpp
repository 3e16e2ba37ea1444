#include "dfsr/roadmap/row_match.hpp"

#include <algorithm>
#include <bit>

namespace dfsr {

namespace {

// MatchByNormal for K normals (a constant: the loop over them unrolls, their x components
// stay in registers). One pass over the rows, each compared with every normal, x first (it
// rejects almost every row); the same rows as one pass per normal.
template <std::size_t K>
bool MatchRowsByNormal(const Vec3* normals, std::span<const Halfspace> first,
                       std::span<const Halfspace> second,
                       std::array<const Halfspace*, kLpMaxDim>& rows) {
  double nx[K];
  for (std::size_t u = 0; u < K; ++u) nx[u] = normals[u].x();
  std::array<const Halfspace*, kLpMaxDim> best{};
  for (const std::span<const Halfspace> list : {first, second})
    for (const Halfspace& r : list) {
      const double rx = r.n.x();
      for (std::size_t u = 0; u < K; ++u)
        if (rx == nx[u] && r.n.y() == normals[u].y() && r.n.z() == normals[u].z() &&
            (best[u] == nullptr || r.d < best[u]->d))
          best[u] = &r;
    }
  for (std::size_t u = 0; u < K; ++u) {
    if (best[u] == nullptr) return false;
    for (std::size_t v = 0; v < u; ++v)
      if (best[v] == best[u]) return false;
    rows[u] = best[u];
  }
  return true;
}

}  // namespace

bool MatchByNormal(std::span<const Vec3> normals, std::span<const Halfspace> first,
                   std::span<const Halfspace> second,
                   std::array<const Halfspace*, kLpMaxDim>& rows) {
  switch (normals.size()) {
    case 1:
      return MatchRowsByNormal<1>(normals.data(), first, second, rows);
    case 2:
      return MatchRowsByNormal<2>(normals.data(), first, second, rows);
    case 3:
      return MatchRowsByNormal<3>(normals.data(), first, second, rows);
    case 4:
      return MatchRowsByNormal<4>(normals.data(), first, second, rows);
    default:
      return false;
  }
}

void NormalIndex::Clear(std::size_t capacity, std::size_t roots) {
  if (++epoch_ == kKept || roots != roots_) {  // Wrapped, or other roots: no table is current.
    std::fill(tables_.begin(), tables_.end(), Table{});
    if (epoch_ == kKept) epoch_ = 1;
    roots_ = roots;
    kept_end_ = 0;
    new_roots_.clear();
  }
  // The roots' blocks built since the last Clear join the kept prefix: by offset, each moves
  // down or stays, onto no block still to move.
  std::sort(new_roots_.begin(), new_roots_.end(), [&](NodeId a, NodeId b) {
    return tables_[static_cast<std::size_t>(a)].offset <
           tables_[static_cast<std::size_t>(b)].offset;
  });
  for (NodeId id : new_roots_) {
    Table& t = tables_[static_cast<std::size_t>(id)];
    t.pending = false;
    const std::size_t size = std::size_t{t.mask} + 1;
    std::copy_n(slots_.begin() + t.offset, size, slots_.begin() + kept_end_);
    t.offset = static_cast<std::uint32_t>(kept_end_);
    kept_end_ += size;
  }
  new_roots_.clear();
  if (tables_.size() < capacity) tables_.resize(capacity);
  slots_.resize(kept_end_);
}

void NormalIndex::Build(Table& t, NodeId id, std::span<const Halfspace> rows) {
  // At most half full: a probe ends at an empty slot soon, and a look-up that misses does too.
  const std::size_t size = std::bit_ceil(std::max<std::size_t>(2 * rows.size(), 4));
  const bool root = static_cast<std::size_t>(id) < roots_;
  Slot* slot = nullptr;
  if (root && t.epoch == kKept && std::size_t{t.mask} + 1 == size) {
    slot = slots_.data() + t.offset;  // Its kept block (or this batch's), refilled.
    std::fill(slot, slot + size, Slot{});
  } else {
    if (root && !t.pending) {
      t.pending = true;
      new_roots_.push_back(id);
    }
    t.offset = static_cast<std::uint32_t>(slots_.size());
    t.mask = static_cast<std::uint32_t>(size - 1);
    slots_.resize(slots_.size() + size);
    slot = slots_.data() + t.offset;
  }
  t.epoch = root ? kKept : epoch_;
  t.rows = rows.data();
  t.size = static_cast<std::uint32_t>(rows.size());
  // Rows in order, a later row replacing an equal normal's only if strictly tighter: each slot
  // ends with the first of the tightest rows of its normal, the scan's choice within one list.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::uint32_t h = Hash(rows[i].n);
    for (std::uint32_t j = h & t.mask;; j = (j + 1) & t.mask) {
      Slot& s = slot[j];
      if (s.row < 0) {
        s = {h, static_cast<std::int32_t>(i)};
        break;
      }
      const Halfspace& r = rows[static_cast<std::size_t>(s.row)];
      if (s.hash == h && r.n == rows[i].n) {
        if (rows[i].d < r.d) s.row = static_cast<std::int32_t>(i);
        break;
      }
    }
  }
}

int NormalIndex::Find(const Table& t, std::span<const Halfspace> rows, const Vec3& n,
                      std::uint32_t h) const {
  const Slot* slot = slots_.data() + t.offset;
  for (std::uint32_t j = h & t.mask;; j = (j + 1) & t.mask) {
    const Slot& s = slot[j];
    if (s.row < 0) return -1;
    if (s.hash == h && rows[static_cast<std::size_t>(s.row)].n == n) return s.row;
  }
}

bool NormalIndex::Match(std::span<const Vec3> normals, std::span<const std::uint32_t> hashes,
                        NodeId first_id, std::span<const Halfspace> first, NodeId second_id,
                        std::span<const Halfspace> second,
                        std::array<const Halfspace*, kLpMaxDim>& rows) {
  if (normals.empty() || normals.size() > static_cast<std::size_t>(kLpMaxDim) ||
      hashes.size() != normals.size())
    return false;
  const Table& ta = Of(first_id, first);
  const Table& tb = Of(second_id, second);
  // The scan keeps, of the rows with normal n in first then second, the first of the smallest
  // d (it replaces only on a strictly smaller d). With non-NaN offsets that is the minimum of
  // the two lists' own choices, first's on a tie: what the tables hold, combined here. A row
  // is found by pointer, so two normals that find the same row fail as in the scan.
  for (std::size_t u = 0; u < normals.size(); ++u) {
    const std::uint32_t h = hashes[u];
    const int i = Find(ta, first, normals[u], h);
    const int j = Find(tb, second, normals[u], h);
    const Halfspace* best = i < 0 ? nullptr : &first[static_cast<std::size_t>(i)];
    if (j >= 0 && (best == nullptr || second[static_cast<std::size_t>(j)].d < best->d))
      best = &second[static_cast<std::size_t>(j)];
    if (best == nullptr) return false;
    for (std::size_t v = 0; v < u; ++v)
      if (rows[v] == best) return false;
    rows[u] = best;
  }
  return true;
}

}  // namespace dfsr
