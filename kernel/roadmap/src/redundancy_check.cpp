#include "dfsr/roadmap/redundancy_check.hpp"

#include <algorithm>
#include <cmath>

namespace dfsr {

RedundancyCheck::RedundancyCheck(double tolerance)
    : tolerance_(tolerance), pad_(std::max(tolerance, 1e-9)) {
  if (!(std::isfinite(tolerance) && tolerance >= 0.0))
    throw Error("RedundancyCheck: tolerance must be finite and >= 0");
}

}  // namespace dfsr
