// 64-bit FNV-1a, dfsr's one non-cryptographic hash: map checksums, results-database cell keys,
// scenario obstacle streams, report bootstrap seeds and the determinism test's roadmap hash.
// Each of those values is pinned somewhere, so this function must never change.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace dfsr {

/// Incremental 64-bit FNV-1a (Fowler-Noll-Vo): from the offset basis, h = (h ^ byte) * prime
/// for every byte in order. The same byte sequence gives the same value on every platform.
class Fnv1a {
 public:
  static constexpr std::uint64_t kOffsetBasis = 0xCBF29CE484222325ULL;
  static constexpr std::uint64_t kPrime = 0x100000001B3ULL;

  /// Hashes one byte.
  constexpr Fnv1a& AddByte(std::uint8_t byte) {
    h_ = (h_ ^ byte) * kPrime;
    return *this;
  }

  /// Hashes the characters of `s` (as unsigned bytes).
  constexpr Fnv1a& AddString(std::string_view s) {
    for (const char c : s) AddByte(static_cast<std::uint8_t>(c));
    return *this;
  }

  /// Hashes the low `bytes` bytes of `word`, least significant first: the same value whatever
  /// the machine's byte order (for checksums pinned across platforms).
  constexpr Fnv1a& AddLittleEndian(std::uint64_t word, int bytes) {
    for (int b = 0; b < bytes; ++b) AddByte(static_cast<std::uint8_t>(word >> (8 * b)));
    return *this;
  }

  /// Hashes `n` bytes of memory as they lie (the machine's byte order).
  Fnv1a& AddBytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) AddByte(p[i]);
    return *this;
  }

  /// The hash of everything added so far (the offset basis if nothing was).
  constexpr std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = kOffsetBasis;
};

/// FNV-1a of the characters of `s`.
constexpr std::uint64_t Fnv1aOf(std::string_view s) { return Fnv1a().AddString(s).value(); }

}  // namespace dfsr
