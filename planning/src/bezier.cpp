#include "dfsr/planning/bezier.hpp"

#include <algorithm>

namespace dfsr::planning {

std::vector<Vec3> BezierPiece::DerivativeControl(int r) const {
  std::vector<Vec3> c = control;
  for (int k = 0; k < r && c.size() > 1; ++k) {
    const double scale = static_cast<double>(c.size() - 1) / duration;
    for (std::size_t i = 0; i + 1 < c.size(); ++i) c[i] = scale * (c[i + 1] - c[i]);
    c.pop_back();
  }
  if (r > degree()) return {Vec3::Zero()};
  return c;
}

Vec3 BezierPiece::Evaluate(double s, int r) const {
  std::vector<Vec3> c = DerivativeControl(r);
  const double u = std::clamp(s / duration, 0.0, 1.0);
  for (std::size_t n = c.size(); n > 1; --n)
    for (std::size_t i = 0; i + 1 < n; ++i) c[i] = (1.0 - u) * c[i] + u * c[i + 1];
  return c.front();
}

PiecewiseBezier::PiecewiseBezier(std::vector<BezierPiece> pieces) : pieces_(std::move(pieces)) {
  for (const BezierPiece& p : pieces_) {
    if (!(p.duration > 0.0) || p.control.empty())
      throw Error("PiecewiseBezier: a piece needs a positive duration and control points");
    start_.push_back(total_);
    total_ += p.duration;
  }
}

std::size_t PiecewiseBezier::PieceAt(double t, double* local) const {
  if (pieces_.empty()) throw Error("PiecewiseBezier: empty trajectory");
  t = std::clamp(t, 0.0, total_);
  auto it = std::upper_bound(start_.begin(), start_.end(), t);
  std::size_t i = static_cast<std::size_t>(it - start_.begin()) - 1;
  i = std::min(i, pieces_.size() - 1);
  if (local != nullptr) *local = std::min(t - start_[i], pieces_[i].duration);
  return i;
}

Vec3 PiecewiseBezier::Evaluate(double t, int r) const {
  double s = 0.0;
  const std::size_t i = PieceAt(t, &s);
  return pieces_[i].Evaluate(s, r);
}

double PiecewiseBezier::Length(int samples_per_piece) const {
  double len = 0.0;
  for (const BezierPiece& p : pieces_) {
    Vec3 prev = p.Evaluate(0.0);
    for (int k = 1; k <= samples_per_piece; ++k) {
      const Vec3 q = p.Evaluate(p.duration * k / samples_per_piece);
      len += (q - prev).norm();
      prev = q;
    }
  }
  return len;
}

}  // namespace dfsr::planning
