// Quantiles of samples: the one definition behind every median, p95, IQR and bootstrap
// interval dfsr reports.
#pragma once

#include <vector>

namespace dfsr::reports {

/// Quantile q in [0, 1] of sorted, non-empty data by linear interpolation between closest
/// ranks (Hyndman & Fan type 7, the default of NumPy and R): h = (n - 1) q. It is continuous
/// in the data, and for the median it gives the usual mean of the two middle values.
double Quantile(const std::vector<double>& sorted, double q);

}  // namespace dfsr::reports
