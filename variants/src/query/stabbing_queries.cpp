#include "dfsr/variants/stabbing_queries.hpp"

#include <cmath>

#include "dfsr/geometry/obb_fit.hpp"

namespace dfsr::variants {

void BoxQuery::DoCandidates(const StabbingIndex& index, const Obb& inflated,
                            std::vector<int>& out) const {
  index.QueryBox(inflated.Bounds(), out);
}

PointQuery::PointQuery(double spacing) : spacing_(spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw Error("stabbing query points: spacing must be finite and > 0");
}

void PointQuery::DoCandidates(const StabbingIndex& index, const Obb& inflated,
                              std::vector<int>& out) const {
  // A grid over the whole box, faces and corners included: n_a + 1 samples along axis a.
  int n[3];
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1, static_cast<int>(std::ceil(2.0 * inflated.half[a] / spacing_)));
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        const Vec3 u(-1.0 + 2.0 * i / n[0], -1.0 + 2.0 * j / n[1], -1.0 + 2.0 * k / n[2]);
        index.QueryPoint(inflated.center + inflated.rotation * u.cwiseProduct(inflated.half), out);
      }
}

CloudQuery::CloudQuery(double spacing) : spacing_(spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw Error("stabbing query cloud: spacing must be finite and > 0");
}

void CloudQuery::DoCandidates(const StabbingIndex& index, const Obb& inflated,
                              std::vector<int>& out) const {
  for (const Vec3& p : SurfaceCloud(inflated, spacing_)) index.QueryPoint(p, out);
}

}  // namespace dfsr::variants
