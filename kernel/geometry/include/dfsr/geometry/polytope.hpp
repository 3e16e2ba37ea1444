// Convex polytope in H-representation: rows n·x <= d with unit normals n.
#pragma once

#include <span>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr {

/// One half-space n·x <= d. Invariant inside a Polytope: |n| = 1, so d - n·x is a distance.
struct Halfspace {
  Vec3 n = Vec3::UnitX();
  double d = 0.0;

  double SignedDistance(const Vec3& x) const { return n.dot(x) - d; }  ///< > 0 outside.
  /// The complement's closure {n·x >= d}, written as a row (-n)·x <= -d.
  Halfspace Flipped() const { return {-n, -d}; }
};

/// Tolerances of the kernel (metres). Each operation documents which one it uses.
struct Tolerance {
  /// Point containment: n·x <= d + kContain. Float noise on 50 m maps is ~1e-14 m.
  static constexpr double kContain = 1e-9;
  /// A row whose normal has length below this is a zero row: an error.
  static constexpr double kZeroRow = 1e-12;
};

/// H-polytope. Rows are stored contiguously (one allocation for all rows); normals are unit.
/// The polytope may be empty or unbounded; operations that need a bounded one say so.
class Polytope {
 public:
  Polytope() = default;

  /// Adds n·x <= d; n is normalised (d scaled alike). Throws dfsr::Error on a zero or
  /// non-finite row.
  void AddRow(const Vec3& n, double d);
  /// Adds a row that is already unit (checked in debug builds only).
  void AddUnitRow(const Halfspace& h) { rows_.push_back(h); }
  void Reserve(std::size_t m) { rows_.reserve(m); }
  /// No rows, keeping the storage for the rows added next.
  void ClearRows() { rows_.clear(); }

  static Polytope FromAabb(const Aabb& box);
  /// Rows of both (the intersection); no redundancy removal.
  static Polytope Intersection(const Polytope& a, const Polytope& b);

  std::span<const Halfspace> rows() const { return rows_; }
  std::size_t size() const { return rows_.size(); }
  bool empty_rows() const { return rows_.empty(); }
  const Halfspace& row(std::size_t i) const { return rows_[i]; }

  /// max_i (n_i·x - d_i): <= 0 inside, > 0 outside (a lower bound on the distance outside).
  double MaxViolation(const Vec3& x) const;
  /// x satisfies every row within tol (default Tolerance::kContain).
  bool Contains(const Vec3& x, double tol = Tolerance::kContain) const;

  /// Keeps only the rows whose indices are listed (in that order).
  Polytope Subset(std::span<const int> keep) const;

  friend bool operator==(const Polytope& a, const Polytope& b);

 private:
  std::vector<Halfspace> rows_;
};

}  // namespace dfsr
