// Axis-aligned box [lo, hi].
#pragma once

#include "dfsr/geometry/types.hpp"

namespace dfsr {

struct Aabb {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());

  static Aabb FromCorners(const Vec3& lo, const Vec3& hi) { return {lo, hi}; }
  static Aabb Centered(const Vec3& c, const Vec3& half) { return {c - half, c + half}; }

  bool IsEmpty() const { return (lo.array() > hi.array()).any(); }
  void Extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Extend(const Aabb& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Vec3 Center() const { return 0.5 * (lo + hi); }
  Vec3 Size() const { return hi - lo; }
  bool Contains(const Vec3& p, double tol = 0.0) const {
    return (p.array() >= lo.array() - tol).all() && (p.array() <= hi.array() + tol).all();
  }
  /// Closed-box overlap (touching boxes overlap).
  bool Overlaps(const Aabb& b, double tol = 0.0) const {
    return (lo.array() <= b.hi.array() + tol).all() && (b.lo.array() <= hi.array() + tol).all();
  }
  Aabb Intersection(const Aabb& b) const { return {lo.cwiseMax(b.lo), hi.cwiseMin(b.hi)}; }
  Aabb Padded(double pad) const { return {lo.array() - pad, hi.array() + pad}; }
  /// Padded(pad).Contains(inner.lo) && Padded(pad).Contains(inner.hi): the same comparisons of
  /// the same values, per coordinate, lo's then hi's, stopping at the first that fails (so
  /// false if any value is NaN), with no padded box made. Inline: RedundancyCheck::Contains's
  /// pre-test, on every ordered pair of a leaf's pieces.
  bool ContainsPadded(const Aabb& inner, double pad) const {
    for (int i = 0; i < 3; ++i)
      if (!(inner.lo[i] >= lo[i] - pad) || !(inner.lo[i] <= hi[i] + pad)) return false;
    for (int i = 0; i < 3; ++i)
      if (!(inner.hi[i] >= lo[i] - pad) || !(inner.hi[i] <= hi[i] + pad)) return false;
    return true;
  }
};

}  // namespace dfsr
