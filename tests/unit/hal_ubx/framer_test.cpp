// UBX framer on hand-built frames: checksum, zero-length payloads, oversize
// lengths, and a bad frame that hides a real one.
#include <gtest/gtest.h>

#include <vector>

#include "hal/ubx/ubx_framer.hpp"
#include "hal/ubx/ubx_writer.hpp"

namespace skyray::hal {
namespace {

struct Collect : UbxFrameHandler {
  std::vector<std::vector<std::uint8_t>> payloads;
  std::vector<std::pair<int, int>> ids;
  void on_ubx_frame(const UbxFrame& f) override {
    ids.emplace_back(f.msg_class, f.msg_id);
    payloads.emplace_back(f.payload, f.payload + f.length);
  }
};

std::vector<std::uint8_t> frame(std::uint8_t cls, std::uint8_t id, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(payload.size() + 8);
  const auto n = write_ubx_frame(cls, id, payload.data(), payload.size(), out.data(), out.size());
  EXPECT_TRUE(n.ok());
  return out;
}

TEST(UbxChecksum, PublishedPollFrames) {
  // UBX-MON-VER poll "B5 62 0A 04 00 00 0E 34" and CFG-PRT poll "B5 62 06 00 00 00 06 18",
  // as printed in u-blox application notes and used by many drivers.
  EXPECT_EQ(frame(0x0A, 0x04, {}), (std::vector<std::uint8_t>{0xB5, 0x62, 0x0A, 0x04, 0x00, 0x00, 0x0E, 0x34}));
  EXPECT_EQ(frame(0x06, 0x00, {}), (std::vector<std::uint8_t>{0xB5, 0x62, 0x06, 0x00, 0x00, 0x00, 0x06, 0x18}));
  // Hand-computed: class 1, id 2, len 1, payload 3 -> A = 1+2+1+0+3 = 7, B = 1+3+4+4+7 = 19.
  const auto f = frame(0x01, 0x02, {0x03});
  EXPECT_EQ(f[7], 7);
  EXPECT_EQ(f[8], 19);
}

TEST(UbxFramer, ZeroLengthPayloadIsAFrame) {
  Collect c;
  UbxFramer<64> fr(&c);
  const auto f = frame(0x0A, 0x04, {});
  fr.feed(f.data(), f.size());
  ASSERT_EQ(c.ids.size(), 1u);
  EXPECT_TRUE(c.payloads[0].empty());
  EXPECT_EQ(fr.stats().frames_ok, 1u);
  EXPECT_EQ(fr.buffered(), 0u);
}

TEST(UbxFramer, OversizeLengthIsRejectedAndNextFrameFound) {
  Collect c;
  UbxFramer<64> fr(&c);
  std::vector<std::uint8_t> s = {0xB5, 0x62, 0x02, 0x15, 0x41, 0x00};  // length 65 > 64
  const auto good = frame(0x01, 0x07, std::vector<std::uint8_t>(64, 0xAA));
  s.insert(s.end(), good.begin(), good.end());
  for (auto b : s) fr.feed(&b, 1);
  ASSERT_EQ(c.ids.size(), 1u);
  EXPECT_EQ(c.ids[0], (std::pair<int, int>{1, 7}));
  EXPECT_EQ(fr.stats().oversize, 1u);
  EXPECT_EQ(fr.stats().bytes_skipped, 6u);
  EXPECT_EQ(fr.max_payload(), 64u);
}

TEST(UbxFramer, RealFrameInsideABadFrameIsNotSkipped) {
  const auto inner = frame(0x02, 0x13, {1, 2, 3, 4, 5, 6, 7, 8});
  std::vector<std::uint8_t> payload(40, 0x11);
  std::copy(inner.begin(), inner.end(), payload.begin() + 10);
  auto outer = frame(0x02, 0x15, payload);
  outer.back() ^= 0xFF;  // corrupt CK_B
  for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{1000}}) {
    Collect c;
    UbxFramer<> fr(&c);
    for (std::size_t i = 0; i < outer.size(); i += chunk) fr.feed(outer.data() + i, std::min(chunk, outer.size() - i));
    ASSERT_EQ(c.ids.size(), 1u) << chunk;
    EXPECT_EQ(c.ids[0], (std::pair<int, int>{2, 0x13}));
    EXPECT_EQ(c.payloads[0], (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8}));
    EXPECT_EQ(fr.stats().bad_checksum, 1u);
    // Everything but the inner frame was skipped.
    EXPECT_EQ(fr.stats().bytes_skipped, outer.size() - inner.size());
  }
}

TEST(UbxFramer, SyncSplitAcrossFeedsAndFalseSync) {
  Collect c;
  UbxFramer<> fr(&c);
  const auto f = frame(0x01, 0x07, {9, 9});
  const std::uint8_t pre[] = {0xB5, 0xB5, 0x00, 0xB5};
  fr.feed(pre, sizeof pre);
  fr.feed(f.data(), 1);
  fr.feed(f.data() + 1, f.size() - 1);
  ASSERT_EQ(c.ids.size(), 1u);
  EXPECT_EQ(fr.stats().bytes_skipped, 4u);
}

TEST(UbxFramer, ByteAccountingAddsUp) {
  Collect c;
  UbxFramer<128> fr(&c);
  std::vector<std::uint8_t> s;
  std::uint64_t good_bytes = 0;
  for (int k = 0; k < 20; ++k) {
    const auto f = frame(0x02, static_cast<std::uint8_t>(k), std::vector<std::uint8_t>(static_cast<std::size_t>(k * 5), 0xB5));
    s.insert(s.end(), f.begin(), f.end());
    good_bytes += f.size();
    s.push_back(0xB5);
    s.push_back(0x62);  // a false sync that must be skipped
  }
  fr.feed(s.data(), s.size());
  EXPECT_EQ(c.ids.size(), 20u);
  EXPECT_EQ(fr.stats().frames_ok + 0u, 20u);
  EXPECT_EQ(fr.stats().bytes_skipped + good_bytes + fr.buffered(), s.size());
}

}  // namespace
}  // namespace skyray::hal
