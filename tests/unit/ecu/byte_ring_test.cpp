// ByteRing: the UART ring between the receive ISR and the main loop.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "hal/app/byte_ring.hpp"

namespace skyray::hal {
namespace {

TEST(ByteRing, WrapsAroundAndKeepsOrder) {
  ByteRing<8> r;
  std::uint8_t in[5] = {1, 2, 3, 4, 5}, out[8] = {};
  EXPECT_EQ(r.push(in, 5), 5u);
  EXPECT_EQ(r.pop(out, 3), 3u);  // 1 2 3
  EXPECT_EQ(out[2], 3);
  EXPECT_EQ(r.push(in, 5), 5u);  // indices 5..9 wrap past 8
  EXPECT_EQ(r.size(), 7u);
  EXPECT_EQ(r.pop(out, 8), 7u);
  const std::uint8_t want[7] = {4, 5, 1, 2, 3, 4, 5};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out[i], want[i]) << i;
  EXPECT_EQ(r.overrun_bytes(), 0u);
}

TEST(ByteRing, FullRingCountsOverrunInsteadOfOverwriting) {
  ByteRing<4> r;
  std::uint8_t in[6] = {9, 8, 7, 6, 5, 4}, out[4] = {};
  EXPECT_EQ(r.push(in, 6), 4u);
  EXPECT_EQ(r.overrun_bytes(), 2u);
  EXPECT_EQ(r.pop(out, 4), 4u);
  EXPECT_EQ(out[0], 9);
  EXPECT_EQ(out[3], 6);
  EXPECT_EQ(r.pop(out, 4), 0u);
}

// One producer thread and one consumer thread (as ISR and main loop): every
// byte of a known sequence arrives once and in order (run under TSan/ASan too).
TEST(ByteRing, ConcurrentProducerConsumerDeliversTheSequence) {
  static ByteRing<64> r;
  constexpr int kTotal = 200000;
  std::thread producer([] {
    int sent = 0;
    std::uint8_t chunk[7];
    while (sent < kTotal) {
      int n = 0;
      for (; n < 7 && sent + n < kTotal; ++n) chunk[n] = static_cast<std::uint8_t>((sent + n) * 31);
      std::size_t done = 0;
      while (done < static_cast<std::size_t>(n)) {
        const std::size_t room = 64 - r.size();
        const std::size_t want = std::min(room, static_cast<std::size_t>(n) - done);
        if (want > 0) done += r.push(chunk + done, want);
      }
      sent += n;
    }
  });
  int got = 0, bad = 0;
  std::uint8_t out[16];
  while (got < kTotal) {
    const std::size_t k = r.pop(out, sizeof out);
    for (std::size_t i = 0; i < k; ++i, ++got)
      if (out[i] != static_cast<std::uint8_t>(got * 31)) ++bad;
  }
  producer.join();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(r.overrun_bytes(), 0u);
}

}  // namespace
}  // namespace skyray::hal
