#include "dfsr/reports/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/quantile.hpp"

namespace dfsr::reports {

std::string HostProbeTimes::Describe() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "host probe v%d %.2f / %.2f ms before / after the events", version,
                before_ms, after_ms);
  return buf;
}

EventStats EventStats::FromSeconds(std::vector<double> seconds) {
  EventStats s;
  if (seconds.empty()) return s;
  for (double t : seconds) {
    // A negative or non-finite duration is a timer bug; summarising it would hide it.
    if (!std::isfinite(t) || t < 0.0) {
      throw Error("EventStats::FromSeconds: invalid duration " + std::to_string(t) + " s");
    }
  }
  std::sort(seconds.begin(), seconds.end());
  constexpr double kMs = 1e3;
  s.count = seconds.size();
  s.total_s = std::accumulate(seconds.begin(), seconds.end(), 0.0);
  s.mean_ms = kMs * s.total_s / static_cast<double>(s.count);
  s.median_ms = kMs * Quantile(seconds, 0.5);
  s.p95_ms = kMs * Quantile(seconds, 0.95);
  s.max_ms = kMs * seconds.back();
  return s;
}

}  // namespace dfsr::reports
