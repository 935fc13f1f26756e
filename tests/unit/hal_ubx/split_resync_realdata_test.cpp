// Stream robustness on the real fixtures: any chunking gives the same output,
// and garbage, bit flips and truncation cost only the damaged frame.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "hal/ubx/ubx_decoder.hpp"
#include "tests/unit/hal_ubx/test_files.hpp"

namespace skyray::hal {
namespace {

/// FNV-1a digest of everything the decoder reports.
struct DigestSink : UbxMessageSink {
  std::uint64_t h = 1469598103934665603ull;
  int frames = 0, epochs = 0;
  void mix(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void on_frame(const UbxFrame& f) override {
    ++frames;
    mix(&f.msg_class, 1);
    mix(&f.msg_id, 1);
    mix(&f.length, 2);
    mix(f.payload, f.length);
  }
  void on_obs_epoch(const ObsEpoch& e) override {
    ++epochs;
    mix(&e.time.sec, sizeof e.time.sec);
    mix(&e.time.frac, sizeof e.time.frac);
    for (int i = 0; i < e.n; ++i) {
      mix(&e.sats[i].sat, sizeof e.sats[i].sat);
      for (const SignalObs& s : e.sats[i].sig) {
        mix(&s.pr_m, 8);
        mix(&s.cp_cyc, 8);
        mix(&s.dop_hz, 8);
        mix(&s.cn0_dbhz, 8);
        mix(&s.lli, 1);
      }
    }
  }
};

std::vector<std::uint8_t> both_fixtures() {
  auto a = test::read_binary(test::rawx_fixture("pygpsdata-RXMRAWX.ubx"));
  const auto b = test::read_binary(test::rawx_fixture("pygpsdata-RXM.ubx"));
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct StreamResult {
  std::uint64_t digest;
  int frames;
  UbxFramerStats stats;
};

template <typename Chunker>
StreamResult run(const std::vector<std::uint8_t>& bytes, Chunker chunk) {
  DigestSink sink;
  auto* dec = new UbxDecoder(&sink);
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    std::size_t n = chunk(pos);
    if (n == 0) n = 1;
    if (n > bytes.size() - pos) n = bytes.size() - pos;
    dec->feed(bytes.data() + pos, n);
    pos += n;
  }
  // A false sync in garbage near the end can wait for more bytes than the file
  // has left; flush() settles it (and is a no-op on a clean stream).
  dec->flush();
  StreamResult r{sink.h, sink.frames, dec->framer_stats()};
  delete dec;
  return r;
}

TEST(SplitResyncRealData, EveryCutPointAndOneByteChunksGiveIdenticalOutput) {
  const auto bytes = both_fixtures();
  ASSERT_EQ(bytes.size(), 10384u + 1525u);
  const StreamResult whole = run(bytes, [&](std::size_t) { return bytes.size(); });
  EXPECT_EQ(whole.frames, 14 + 5);
  EXPECT_EQ(whole.stats.bytes_skipped, 0u);
  const StreamResult ones = run(bytes, [](std::size_t) { return std::size_t{1}; });
  EXPECT_EQ(ones.digest, whole.digest);
  for (std::size_t cut = 1; cut < bytes.size(); ++cut) {
    const StreamResult r = run(bytes, [&](std::size_t pos) { return pos < cut ? cut - pos : bytes.size(); });
    ASSERT_EQ(r.digest, whole.digest) << "cut at " << cut;
  }
  std::mt19937 rng(7);
  for (int k = 0; k < 50; ++k) {
    const StreamResult r = run(bytes, [&](std::size_t) { return std::size_t{1} + rng() % 900; });
    ASSERT_EQ(r.digest, whole.digest);
  }
}

std::vector<std::size_t> frame_starts(const std::vector<std::uint8_t>& b) {
  std::vector<std::size_t> s;
  for (std::size_t i = 0; i + 8 <= b.size();) {
    s.push_back(i);
    i += static_cast<std::size_t>(b[i + 4] | (b[i + 5] << 8)) + 8;
  }
  return s;
}

TEST(SplitResyncRealData, GarbageBetweenFramesIsSkippedAndCounted) {
  const auto bytes = both_fixtures();
  const auto starts = frame_starts(bytes);
  ASSERT_EQ(starts.size(), 19u);
  std::mt19937 rng(1);
  std::vector<std::uint8_t> noisy;
  std::size_t garbage = 0;
  for (std::size_t f = 0; f < starts.size(); ++f) {
    const std::size_t n = rng() % 40;
    for (std::size_t k = 0; k < n; ++k) noisy.push_back(static_cast<std::uint8_t>(rng() % 0xB5));  // no sync byte
    garbage += n;
    const std::size_t end = f + 1 < starts.size() ? starts[f + 1] : bytes.size();
    noisy.insert(noisy.end(), bytes.begin() + static_cast<long>(starts[f]), bytes.begin() + static_cast<long>(end));
  }
  const StreamResult clean = run(bytes, [&](std::size_t) { return bytes.size(); });
  const StreamResult r = run(noisy, [](std::size_t) { return std::size_t{13}; });
  EXPECT_EQ(r.digest, clean.digest);
  EXPECT_EQ(r.stats.bytes_skipped, garbage);
  EXPECT_EQ(r.stats.frames_ok, 19u);

  // Random garbage that also contains sync bytes: every real frame is still found.
  std::vector<std::uint8_t> noisy2;
  for (std::size_t f = 0; f < starts.size(); ++f) {
    for (int k = 0; k < 30; ++k) noisy2.push_back(k % 7 == 0 ? 0xB5 : k % 7 == 1 ? 0x62 : static_cast<std::uint8_t>(rng()));
    const std::size_t end = f + 1 < starts.size() ? starts[f + 1] : bytes.size();
    noisy2.insert(noisy2.end(), bytes.begin() + static_cast<long>(starts[f]), bytes.begin() + static_cast<long>(end));
  }
  const StreamResult r2 = run(noisy2, [](std::size_t) { return std::size_t{64}; });
  EXPECT_EQ(r2.digest, clean.digest);
  EXPECT_EQ(r2.stats.frames_ok, 19u);
}

TEST(SplitResyncRealData, BitFlipLosesOnlyThatFrame) {
  const auto bytes = both_fixtures();
  const auto starts = frame_starts(bytes);
  ASSERT_EQ(starts.size(), 19u);  // fails (not passes vacuously) without the fixtures
  for (std::size_t f = 0; f < starts.size(); ++f) {
    auto damaged = bytes;
    damaged[starts[f] + 10] ^= 0x10;  // inside the payload (every frame here is longer than 4 bytes)
    const StreamResult r = run(damaged, [](std::size_t) { return std::size_t{100}; });
    EXPECT_EQ(r.frames, 18) << f;
    EXPECT_EQ(r.stats.bad_checksum, 1u) << f;
  }
}

TEST(SplitResyncRealData, TruncatedFrameDoesNotEatTheNextOne) {
  const auto bytes = both_fixtures();
  const auto starts = frame_starts(bytes);
  ASSERT_EQ(starts.size(), 19u);
  for (std::size_t f = 0; f + 1 < starts.size(); ++f) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(starts[f + 1] - 5));
    cut.insert(cut.end(), bytes.begin() + static_cast<long>(starts[f + 1]), bytes.end());
    const StreamResult r = run(cut, [](std::size_t) { return std::size_t{256}; });
    // The truncated frame waits for its full length, fails its checksum, and the
    // rescan from its sync + 1 finds the following frames.
    EXPECT_EQ(r.frames, 18) << f;
    EXPECT_EQ(r.stats.frames_ok, 18u) << f;
  }
}

}  // namespace
}  // namespace skyray::hal
