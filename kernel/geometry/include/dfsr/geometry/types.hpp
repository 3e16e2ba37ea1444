// Basic numeric types and the error type used across dfsr.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace dfsr {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Index3 = Eigen::Vector3i;

/// Every error dfsr reports on bad input: the message names the problem (and the file or the
/// parameter, where there is one).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

inline bool AllFinite(const Vec3& v) { return v.allFinite(); }

}  // namespace dfsr
