// Matching remembered rows by their normals (the door builder's warm certificate and warm-started
// LP): for each normal, the tightest row with exactly that normal in two row lists. The scan
// (MatchByNormal) is the reference; NormalIndex answers the same from per-piece tables.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "dfsr/geometry/lp.hpp"
#include "dfsr/geometry/polytope.hpp"
#include "dfsr/roadmap/hierarchy.hpp"

namespace dfsr {

/// For each of `normals` (1 to kLpMaxDim of them), the tightest row (smallest d) whose normal
/// == it in `first` then `second`, the first on ties (of rows with equal normals only the
/// tightest can be active): rows[u]. False if a normal has no row, or two normals share one.
/// One pass over the rows.
bool MatchByNormal(std::span<const Vec3> normals, std::span<const Halfspace> first,
                   std::span<const Halfspace> second,
                   std::array<const Halfspace*, kLpMaxDim>& rows);

/// Tables from a row's normal to the tightest row with that normal (the first on ties), one
/// per node, built on first use and kept until the next Clear: within one door batch the
/// hierarchy does not change, so a node id names one piece (ids are recycled only between
/// batches). The tables of roots (ids below Clear's `roots`) outlive Clear: a root is never
/// modified nor recycled, so its table is a pure function of rows that stay the same (it is
/// rebuilt if asked with another list: another address or size). Not thread-safe: one per
/// thread.
class NormalIndex {
 public:
  /// Forgets every table but the roots' (a new batch: other ids may have been recycled); ids
  /// below `capacity`, of which those below `roots` are roots (another count: forgets all).
  void Clear(std::size_t capacity, std::size_t roots = 0);
  /// MatchByNormal(normals, first, second, rows) - the same answer, bit for bit - with
  /// first = the rows of node first_id and second = those of second_id (ids below Clear's
  /// capacity; each id's rows the same since Clear), hashes[u] = Hash(normals[u]). The rows'
  /// offsets must not be NaN (a polytope's rows are finite).
  bool Match(std::span<const Vec3> normals, std::span<const std::uint32_t> hashes, NodeId first_id,
             std::span<const Halfspace> first, NodeId second_id, std::span<const Halfspace> second,
             std::array<const Halfspace*, kLpMaxDim>& rows);
  /// The table's hash of a normal: -0.0 hashes as 0.0 (they compare equal).
  static std::uint32_t Hash(const Vec3& n) {
    // x + 0.0 is +0.0 for x = -0.0 (round to nearest) and x otherwise: rows that compare equal
    // hash equal. The multiplies carry every bit upwards; the high half is the hash.
    auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x + 0.0); };
    std::uint64_t x = bits(n.x()) * 0x9E3779B97F4A7C15ULL + bits(n.y()) * 0xC2B2AE3D27D4EB4FULL +
                      bits(n.z()) * 0x165667B19E3779F9ULL;
    x ^= x >> 29U;
    x *= 0xBF58476D1CE4E5B9ULL;
    return static_cast<std::uint32_t>(x >> 32U);
  }

 private:
  struct Slot {
    std::uint32_t hash = 0;
    std::int32_t row = -1;  ///< -1: empty.
  };
  /// A root's table's epoch: current at every epoch.
  static constexpr std::uint32_t kKept = 0xFFFFFFFFU;
  struct Table {
    std::uint32_t epoch = 0;  ///< Built since the Clear that set epoch_ to this, or kKept.
    std::uint32_t offset = 0, mask = 0;
    std::uint32_t size = 0;           ///< A root's: the rows it was built from.
    const Halfspace* rows = nullptr;  ///< (Another list rebuilds it.)
    bool pending = false;             ///< A root's block outside the kept prefix (in new_roots_).
  };
  const Table& Of(NodeId id, std::span<const Halfspace> rows) {
    Table& t = tables_[static_cast<std::size_t>(id)];
    if (t.epoch != epoch_ && (t.epoch != kKept || t.rows != rows.data() || t.size != rows.size()))
      Build(t, id, rows);
    return t;
  }
  /// Fills t with the table of `rows`: a new block at the end of slots_ (a root rebuilt at its
  /// former size: its block).
  void Build(Table& t, NodeId id, std::span<const Halfspace> rows);
  /// The index in `rows` (t's) of the tightest row with normal n (hash h), -1 if none.
  int Find(const Table& t, std::span<const Halfspace> rows, const Vec3& n, std::uint32_t h) const;
  std::vector<Table> tables_;  ///< By node id.
  /// Every table's open-addressing slots, one block each; the roots' kept blocks first.
  std::vector<Slot> slots_;
  std::size_t kept_end_ = 0;       ///< slots_[0, kept_end_): roots' blocks, kept by Clear.
  std::vector<NodeId> new_roots_;  ///< Roots whose blocks Clear must move into that prefix.
  std::size_t roots_ = 0;
  std::uint32_t epoch_ = 0;
};

}  // namespace dfsr
