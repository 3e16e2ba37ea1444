#include "dfsr/geometry/kernel_range.hpp"

#include <algorithm>
#include <sstream>

#include "dfsr/geometry/lp.hpp"

namespace dfsr {

void RequireKernelRange(const Aabb& box, const std::string& what) {
  static_assert(kMaxKernelCoordinate <= 0.5 * LpOptions{}.bound);
  const double reach = std::max(box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff());
  if (reach <= kMaxKernelCoordinate) return;  // NaN fails too: a non-finite box is refused.
  std::ostringstream m;
  m.precision(12);
  m << what << ": bounds [" << box.lo.transpose() << "] .. [" << box.hi.transpose() << "] reach "
    << reach << " m from the origin, beyond the kernel's range of +-" << kMaxKernelCoordinate
    << " m (its LPs box every coordinate to +-1e4 m); move the map into a local frame "
       "(subtract its origin: LoadMap does this for map files and reports the shift)";
  throw Error(m.str());
}

}  // namespace dfsr
