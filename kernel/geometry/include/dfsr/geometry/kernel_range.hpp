// Where the kernel can work: coordinates within the LP's variable box (LpOptions::bound).
#pragma once

#include <string>

#include "dfsr/geometry/aabb.hpp"

namespace dfsr {

/// The largest coordinate magnitude (m) of a map, polytope or box the kernel works on: half
/// the LP's variable box (LpOptions::bound, 1e4 m), so a polytope and every ball the LPs look
/// for in it lie well inside that box. Beyond it every LP would report nothing feasible and a
/// roadmap would silently come out empty: a map there (georeferenced coordinates, e.g. UTM)
/// must first be moved into a local frame.
inline constexpr double kMaxKernelCoordinate = 0.5e4;

/// Throws dfsr::Error if `box` reaches beyond +-kMaxKernelCoordinate on some axis (or is not
/// finite), naming `what`, the box and the fix (a local frame).
void RequireKernelRange(const Aabb& box, const std::string& what);

}  // namespace dfsr
