// Unit tests of the Xbus framer and MTData2 decoder with hand-built frames
// (values chosen so their encodings are easy to check by hand).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"

namespace {

using namespace skyray;
using Bytes = std::vector<std::uint8_t>;

Bytes frame(std::uint8_t mid, const Bytes& data, bool force_extended = false) {
  Bytes f = {0xFA, 0xFF, mid};
  if (data.size() < 0xFF && !force_extended) {
    f.push_back(static_cast<std::uint8_t>(data.size()));
  } else {
    f.push_back(0xFF);
    f.push_back(static_cast<std::uint8_t>(data.size() >> 8));
    f.push_back(static_cast<std::uint8_t>(data.size()));
  }
  f.insert(f.end(), data.begin(), data.end());
  unsigned sum = 0;
  for (std::size_t i = 1; i < f.size(); ++i) sum += f[i];
  f.push_back(static_cast<std::uint8_t>(0x100 - (sum & 0xFF)));
  return f;
}

void item(Bytes& b, std::uint16_t xdi, const Bytes& content) {
  b.push_back(static_cast<std::uint8_t>(xdi >> 8));
  b.push_back(static_cast<std::uint8_t>(xdi));
  b.push_back(static_cast<std::uint8_t>(content.size()));
  b.insert(b.end(), content.begin(), content.end());
}

Bytes be32(std::uint32_t v) { return {std::uint8_t(v >> 24), std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v)}; }
Bytes cat(std::vector<Bytes> v) {
  Bytes o;
  for (auto& x : v) o.insert(o.end(), x.begin(), x.end());
  return o;
}

struct Collected {
  std::vector<std::uint8_t> mids;
  std::vector<Bytes> data;
};

template <std::size_t N>
Collected run(hal::XbusFramer<N>& f, const Bytes& s, std::size_t chunk) {
  Collected c;
  for (std::size_t pos = 0; pos < s.size();) {
    const std::size_t n = std::min(chunk, s.size() - pos);
    std::size_t used = 0;
    while (used < n) {
      hal::XbusFrame fr;
      bool ready = false;
      used += f.consume(s.data() + pos + used, n - used, fr, ready);
      if (ready) {
        c.mids.push_back(fr.message_id);
        c.data.emplace_back(fr.data, fr.data + fr.size);
      }
    }
    pos += n;
  }
  return c;
}

TEST(XsensMtData2, PrecisionsAndUnits) {
  Bytes p;
  // Acceleration fp16.32: -1.5 = int part -2 (FFFE), fraction 0x80000000; then 0.25, 3.0.
  item(p, 0x4022, cat({be32(0x80000000), {0xFF, 0xFE}, be32(0x40000000), {0x00, 0x00}, be32(0), {0x00, 0x03}}));
  // Rate of turn float32: 1.0 (3F800000), -2.0 (C0000000), 0.5 (3F000000).
  item(p, 0x8020, cat({be32(0x3F800000), be32(0xC0000000), be32(0x3F000000)}));
  // Free acceleration fp12.20: 1.5 = 0x00180000, -1 = 0xFFF00000, 0.
  item(p, 0x4031, cat({be32(0x00180000), be32(0xFFF00000), be32(0)}));
  // Euler float64 in NED (bits 2-3 = 01): 90 deg, -45 deg, 180 deg.
  item(p, 0x2037, cat({be32(0x40568000), be32(0), be32(0xC0468000), be32(0), be32(0x40668000), be32(0)}));
  item(p, 0x1070, be32(1234));                  // SampleTimeCoarse
  item(p, 0x1060, be32(56789));                 // SampleTimeFine
  item(p, 0xE010, {0x07});                      // StatusByte
  item(p, 0x7777, {1, 2, 3});                   // unknown: skipped by size
  item(p, 0x1020, {0xFF, 0xFE});                // PacketCounter 65534
  hal::MtData2 m;
  ASSERT_EQ(hal::decode_mtdata2(p.data(), p.size(), m), Status::kOk);
  EXPECT_DOUBLE_EQ(m.acceleration_mps2[0], -1.5);
  EXPECT_DOUBLE_EQ(m.acceleration_mps2[1], 0.25);
  EXPECT_DOUBLE_EQ(m.acceleration_mps2[2], 3.0);
  EXPECT_DOUBLE_EQ(m.rate_of_turn_radps[0], 1.0);
  EXPECT_DOUBLE_EQ(m.rate_of_turn_radps[1], -2.0);
  EXPECT_DOUBLE_EQ(m.rate_of_turn_radps[2], 0.5);
  EXPECT_DOUBLE_EQ(m.free_acceleration_mps2[0], 1.5);
  EXPECT_DOUBLE_EQ(m.free_acceleration_mps2[1], -1.0);
  EXPECT_NEAR(m.euler_rad[0], M_PI / 2, 1e-15);
  EXPECT_NEAR(m.euler_rad[1], -M_PI / 4, 1e-15);
  EXPECT_NEAR(m.euler_rad[2], M_PI, 1e-15);
  EXPECT_EQ(m.orientation_frame, hal::XsensCoordinates::kNed);
  EXPECT_EQ(m.sample_time_coarse_s, 1234u);
  EXPECT_EQ(m.sample_time_fine, 56789u);
  EXPECT_EQ(hal::xsens_sample_time_ticks(m), 1234u * 10000u + 6789u);
  hal::MtData2 fine_only = m;
  fine_only.present &= ~static_cast<std::uint32_t>(hal::kXsSampleTimeCoarse);
  EXPECT_EQ(hal::xsens_sample_time_ticks(fine_only), 56789u);
  EXPECT_EQ(m.status_byte, 7);
  EXPECT_EQ(m.packet_counter, 65534);
  EXPECT_EQ(m.unknown_items, 1);
  EXPECT_EQ(m.present, hal::kXsAcceleration | hal::kXsRateOfTurn | hal::kXsFreeAcceleration | hal::kXsEulerAngles |
                           hal::kXsSampleTimeCoarse | hal::kXsSampleTimeFine | hal::kXsStatusByte | hal::kXsPacketCounter);
}

TEST(XsensMtData2, WrongSizesAndOverruns) {
  hal::MtData2 m;
  Bytes p;
  item(p, 0x4020, Bytes(8, 0));  // 3 floats need 12
  EXPECT_EQ(hal::decode_mtdata2(p.data(), p.size(), m), Status::kMalformed);
  p.clear();
  item(p, 0x4022, Bytes(12, 0));  // fp16.32 needs 18
  EXPECT_EQ(hal::decode_mtdata2(p.data(), p.size(), m), Status::kMalformed);
  p.clear();
  item(p, 0x1020, {0, 1});
  item(p, 0x1060, {0, 0, 0, 1, 2});  // size byte says 5, counter is 4 bytes
  EXPECT_EQ(hal::decode_mtdata2(p.data(), p.size(), m), Status::kMalformed);
  EXPECT_TRUE(m.present & hal::kXsPacketCounter);  // decoded before the error
  p = {0x10, 0x20, 0x05, 0x00};  // item runs past the payload
  EXPECT_EQ(hal::decode_mtdata2(p.data(), p.size(), m), Status::kMalformed);
  p = {0x10, 0x20};  // header cut
  EXPECT_EQ(hal::decode_mtdata2(p.data(), p.size(), m), Status::kMalformed);
  EXPECT_EQ(hal::decode_mtdata2(nullptr, 0, m), Status::kOk);
  EXPECT_EQ(m.present, 0u);
}

TEST(XbusFramer, ExtendedLengthWithHighByteNotOne) {
  // 600 data bytes: LENH = 0x02, LENL = 0x58 (ethzasl's checksum slip shows
  // only when LENH != 1).
  Bytes p;
  for (int i = 0; i < 36; ++i) item(p, 0x7F00, Bytes(12, static_cast<std::uint8_t>(i)));  // 540 bytes
  item(p, 0x2010, cat({be32(0x3F800000), be32(0), be32(0), be32(0xBF000000)}));          // 19
  item(p, 0xE020, be32(0x00400003));                                                      // 7
  item(p, 0x7F10, Bytes(31, 0xEE));                                                       // 34
  ASSERT_EQ(p.size(), 600u);
  const Bytes f = frame(0x36, p);
  ASSERT_EQ(f[4], 0x02);
  ASSERT_EQ(f[5], 0x58);
  hal::XbusFramer<1024> fr;
  const auto c = run(fr, f, 1);
  ASSERT_EQ(c.mids.size(), 1u);
  ASSERT_EQ(c.data[0].size(), 600u);
  hal::MtData2 m;
  ASSERT_EQ(hal::decode_mtdata2(c.data[0].data(), c.data[0].size(), m), Status::kOk);
  EXPECT_EQ(m.unknown_items, 37);
  EXPECT_DOUBLE_EQ(m.quaternion[0], 1.0);
  EXPECT_DOUBLE_EQ(m.quaternion[3], -0.5);
  EXPECT_EQ(m.status_word, 0x00400003u);
  // A frame one byte larger than the capacity is rejected.
  hal::XbusFramer<599> small;
  EXPECT_TRUE(run(small, f, 50).mids.empty());
  EXPECT_EQ(small.counters().oversize, 1u);
}

TEST(XbusFramer, ResyncKeepsFrameInsideRejectedOne) {
  const Bytes ack = frame(0x31, {});                      // FA FF 31 00 D0
  Bytes fake = {0xFA, 0xFF, 0x36, 0x08};                  // claims 8 data bytes ...
  fake.insert(fake.end(), ack.begin(), ack.end());        // ... which hold a real frame
  fake.insert(fake.end(), {0x11, 0x22, 0x33, 0x44});      // and a checksum that fails
  const Bytes good = frame(0x36, {0x10, 0x20, 0x02, 0x12, 0x34});
  const Bytes stream = cat({{0x00, 0x13, 0x37}, fake, good});
  // A stray preamble in front claims a 54-byte frame (BID FA, MID FF, LEN 36):
  // it is only rejected once enough bytes have arrived, and then everything
  // inside it is rescanned.
  const Bytes stray = cat({{0xFA}, fake, good, Bytes(64, 0x00)});
  for (const Bytes* s : {&stream, &stray}) {
    for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{1000}}) {
      hal::XbusFramer<64> fr;
      const auto c = run(fr, *s, chunk);
      ASSERT_EQ(c.mids, (std::vector<std::uint8_t>{0x31, 0x36})) << chunk;
      EXPECT_EQ(c.data[1], (Bytes{0x10, 0x20, 0x02, 0x12, 0x34}));
      EXPECT_GE(fr.counters().bad_checksum, 1u);
    }
  }
}

TEST(XbusFramer, OversizeRejectedThenNextFrameFound) {
  const Bytes big = frame(0x36, Bytes(200, 0x01));
  const Bytes small = frame(0x36, {0x10, 0x20, 0x02, 0x00, 0x09});
  hal::XbusFramer<64> fr;
  const auto c = run(fr, cat({big, small}), 17);
  ASSERT_EQ(c.mids.size(), 1u);
  EXPECT_EQ(c.data[0], (Bytes{0x10, 0x20, 0x02, 0x00, 0x09}));
  EXPECT_GE(fr.counters().oversize, 1u);
  // Truncated stream: no frame, nothing read past the input.
  hal::XbusFramer<64> t;
  const Bytes cut(small.begin(), small.end() - 1);
  EXPECT_TRUE(run(t, cut, 1).mids.empty());
}

TEST(XbusFramer, ZeroLengthAndExtendedLengthForSmallData) {
  // A zero-length message and an extended-length header used for 3 bytes
  // (legal: the checksum covers FF, LENH, LENL).
  const Bytes s = cat({frame(0x30, {}), frame(0x36, {0x10, 0x20, 0x02, 0xAB, 0xCD} , true)});
  hal::XbusFramer<16> fr;
  const auto c = run(fr, s, 2);
  ASSERT_EQ(c.mids, (std::vector<std::uint8_t>{0x30, 0x36}));
  hal::MtData2 m;
  ASSERT_EQ(hal::decode_mtdata2(c.data[1].data(), c.data[1].size(), m), Status::kOk);
  EXPECT_EQ(m.packet_counter, 0xABCD);
}

}  // namespace
