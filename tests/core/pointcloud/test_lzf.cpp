// LZF: hand-built streams with known output, round trips, and corrupt streams.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/pointcloud/lzf.h"

namespace s4d {
namespace {

std::string decode(const std::vector<std::uint8_t>& in, std::size_t outSize, bool* ok) {
  std::string out(outSize, '\0');
  *ok = lzfDecompress(in.data(), in.size(), reinterpret_cast<std::uint8_t*>(out.data()), outSize);
  return out;
}

TEST(Lzf, HandBuiltStreamsDecodeToKnownBytes) {
  bool ok = false;
  // Literal run "abc" (control 2), then a back reference of 6 bytes at distance 3:
  // control = (6 - 2) << 5 | (3 - 1) >> 8, offset byte = (3 - 1) & 0xff.
  EXPECT_EQ(decode({2, 'a', 'b', 'c', 4 << 5, 2}, 9, &ok), "abcabcabc");
  EXPECT_TRUE(ok);
  // Extended length: 7 << 5 plus a length byte: 7 + 3 + 2 = 12 bytes of 'x' at distance 1.
  EXPECT_EQ(decode({0, 'x', 7 << 5, 3, 0}, 13, &ok), std::string(13, 'x'));
  EXPECT_TRUE(ok);
}

TEST(Lzf, CorruptStreamsAreRejected) {
  bool ok = true;
  decode({2, 'a', 'b', 'c', 4 << 5, 5}, 9, &ok);  // reference before the start
  EXPECT_FALSE(ok);
  decode({5, 'a', 'b'}, 6, &ok);  // literal run past the input end
  EXPECT_FALSE(ok);
  decode({2, 'a', 'b', 'c'}, 2, &ok);  // more output than room
  EXPECT_FALSE(ok);
  decode({2, 'a', 'b', 'c'}, 4, &ok);  // less output than announced
  EXPECT_FALSE(ok);
  decode({2, 'a', 'b', 'c', 7 << 5}, 20, &ok);  // cut inside a reference
  EXPECT_FALSE(ok);
}

void roundTrip(const std::vector<std::uint8_t>& data) {
  const auto packed = lzfCompress(data.data(), data.size());
  EXPECT_LE(packed.size(), lzfMaxCompressedSize(data.size()));
  std::vector<std::uint8_t> back(data.size());
  ASSERT_TRUE(lzfDecompress(packed.data(), packed.size(), back.data(), back.size()));
  EXPECT_EQ(back, data);
}

TEST(Lzf, RoundTripsOfAllKindsOfData) {
  roundTrip({});
  roundTrip({42});
  roundTrip({1, 2});
  std::mt19937 rng(7);
  std::vector<std::uint8_t> random(100000);
  for (auto& b : random) b = static_cast<std::uint8_t>(rng());
  roundTrip(random);
  std::vector<std::uint8_t> zeros(300000, 0);
  roundTrip(zeros);
  const auto packedZeros = lzfCompress(zeros.data(), zeros.size());
  EXPECT_LT(packedZeros.size(), zeros.size() / 50);  // long runs compress ~88:1
  std::vector<std::uint8_t> floats(4 * 50000);
  for (std::size_t i = 0; i < 50000; ++i) {
    const float f = 0.01f * static_cast<float>(i % 1000);
    std::memcpy(&floats[4 * i], &f, 4);
  }
  roundTrip(floats);
}

}  // namespace
}  // namespace s4d
