// Capacities for arrays that go round a storage pool (a piece's rows and geometry): a pooled
// array sized exactly to its first contents reallocates when it is reused for a larger piece.
#pragma once

#include <bit>
#include <cstddef>

namespace dfsr {

/// The capacity to allocate for n elements of a pooled array: n rounded up to a power of two
/// (at least 8), so that an array recycled from one piece holds most other pieces as well.
constexpr std::size_t PooledCapacity(std::size_t n) { return std::bit_ceil(n < 8 ? 8 : n); }

/// Makes room for n elements; an allocation, if one is needed, is of PooledCapacity(n).
template <class Vector>
void ReservePooled(Vector& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(PooledCapacity(n));
}

}  // namespace dfsr
