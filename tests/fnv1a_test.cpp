// FNV-1a 64: the published test vectors, and the three ways of adding bytes agree.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "dfsr/geometry/fnv1a.hpp"

namespace dfsr {
namespace {

TEST(Fnv1a, PublishedVectors) {
  EXPECT_EQ(Fnv1a().value(), 0xCBF29CE484222325ULL);  // Nothing added: the offset basis.
  EXPECT_EQ(Fnv1aOf(""), 0xCBF29CE484222325ULL);
  EXPECT_EQ(Fnv1aOf("a"), 0xAF63DC4C8601EC8CULL);
  EXPECT_EQ(Fnv1aOf("foobar"), 0x85944171F73967E8ULL);
  static_assert(Fnv1aOf("a") == 0xAF63DC4C8601EC8CULL, "usable in constant expressions");
}

TEST(Fnv1a, IncrementalEqualsWhole) {
  Fnv1a h;
  h.AddString("foo").AddByte('b').AddBytes("ar", 2);
  EXPECT_EQ(h.value(), Fnv1aOf("foobar"));
}

TEST(Fnv1a, LittleEndianIsLowByteFirst) {
  const std::uint32_t word = 0x01020304U;
  const unsigned char bytes[] = {0x04, 0x03, 0x02, 0x01};
  EXPECT_EQ(Fnv1a().AddLittleEndian(word, 4).value(), Fnv1a().AddBytes(bytes, 4).value());
  EXPECT_EQ(Fnv1a().AddLittleEndian(word, 4).value(), 0xB345225E3644EDB5ULL);
  // Only the low `bytes` bytes count.
  EXPECT_EQ(Fnv1a().AddLittleEndian(0xFF04U, 1).value(), Fnv1a().AddByte(0x04).value());
  if constexpr (std::endian::native == std::endian::little) {
    EXPECT_EQ(Fnv1a().AddBytes(&word, 4).value(), Fnv1a().AddLittleEndian(word, 4).value());
  }
}

}  // namespace
}  // namespace dfsr
