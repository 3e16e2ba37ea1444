#include "dfsr/geometry/polytope.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace dfsr {

void Polytope::AddRow(const Vec3& n, double d) {
  if (!n.allFinite() || !std::isfinite(d)) {
    std::ostringstream msg;
    msg << "Polytope::AddRow: non-finite row n = (" << n.x() << ", " << n.y() << ", " << n.z()
        << "), d = " << d;
    throw Error(msg.str());
  }
  const double len = n.norm();
  if (len < Tolerance::kZeroRow) {
    std::ostringstream msg;
    msg << "Polytope::AddRow: zero row (|n| = " << len << " < " << Tolerance::kZeroRow << ")";
    throw Error(msg.str());
  }
  rows_.push_back({n / len, d / len});
}

Polytope Polytope::FromAabb(const Aabb& box) {
  Polytope p;
  p.Reserve(6);
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 e = Vec3::Unit(axis);
    p.AddUnitRow({e, box.hi[axis]});
    p.AddUnitRow({-e, -box.lo[axis]});
  }
  return p;
}

Polytope Polytope::Intersection(const Polytope& a, const Polytope& b) {
  Polytope p;
  p.Reserve(a.size() + b.size());
  p.rows_.insert(p.rows_.end(), a.rows_.begin(), a.rows_.end());
  p.rows_.insert(p.rows_.end(), b.rows_.begin(), b.rows_.end());
  return p;
}

double Polytope::MaxViolation(const Vec3& x) const {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Halfspace& h : rows_) worst = std::max(worst, h.SignedDistance(x));
  return worst;
}

bool Polytope::Contains(const Vec3& x, double tol) const {
  for (const Halfspace& h : rows_) {
    if (h.SignedDistance(x) > tol) return false;
  }
  return true;
}

Polytope Polytope::Subset(std::span<const int> keep) const {
  Polytope p;
  p.Reserve(keep.size());
  for (int i : keep) p.rows_.push_back(rows_.at(static_cast<std::size_t>(i)));
  return p;
}

bool operator==(const Polytope& a, const Polytope& b) {
  if (a.rows_.size() != b.rows_.size()) return false;
  for (std::size_t i = 0; i < a.rows_.size(); ++i) {
    if (a.rows_[i].n != b.rows_[i].n || a.rows_[i].d != b.rows_[i].d) return false;
  }
  return true;
}

}  // namespace dfsr
