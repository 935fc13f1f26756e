// Chunking tests on real fixtures: every fixture is cut at every byte
// boundary (two chunks) and fed one byte at a time; the output must be
// identical to the one-shot run. Also truncation and resync after garbage.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "hal/pcap/capture_reader.hpp"
#include "hal/pcap/udp_extractor.hpp"
#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/hal_sensors/capture_builder.hpp"
#include "tests/unit/hal_sensors/sensor_test_io.hpp"

namespace {

using namespace skyray;
using test::Bytes;

// The records of a classic little-endian pcap file, walked here by hand from
// the pcap-savefile(5) layout (independent of the reader under test).
std::vector<test::PcapRecord> walk_pcap(const Bytes& f, std::size_t max_records) {
  std::vector<test::PcapRecord> out;
  auto u32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(f[at] | f[at + 1] << 8 | f[at + 2] << 16 | static_cast<std::uint32_t>(f[at + 3]) << 24);
  };
  for (std::size_t pos = 24; pos + 16 <= f.size() && out.size() < max_records;) {
    const std::uint32_t incl = u32(pos + 8);
    out.push_back({u32(pos), u32(pos + 4), Bytes(f.begin() + static_cast<long>(pos + 16), f.begin() + static_cast<long>(pos + 16 + incl)), 0});
    pos += 16 + incl;
  }
  return out;
}

// Output of the whole chain, flattened: frame timestamps + bytes, then for
// every Velodyne data payload the decoded points.
Bytes pipeline(const Bytes& file, std::size_t cut, std::size_t chunk_after_cut, std::size_t* frames = nullptr) {
  static hal::CaptureReaderWithBuffer<2048> reader;
  static hal::VelodyneDataDecoder decoder;
  static bool init = false;
  if (!init) {
    hal::LaserTable t;
    hal::build_laser_table(hal::VelodyneModel::kVlp16, hal::default_vlp16_calibration(), t);
    decoder.init(t, hal::VelodyneDecoderConfig{});
    init = true;
  }
  static hal::VelodyneDataPacket pkt;
  reader.reset();
  Bytes out;
  std::size_t n_frames = 0;
  auto feed = [&](const std::uint8_t* p, std::size_t n) {
    std::size_t used = 0;
    while (used < n) {
      hal::CapturedFrame f;
      bool ready = false;
      const std::size_t k = reader.consume(p + used, n - used, f, ready);
      used += k;
      if (ready) {
        ++n_frames;
        const auto* ts = reinterpret_cast<const std::uint8_t*>(&f.timestamp_ns);
        out.insert(out.end(), ts, ts + 8);
        out.insert(out.end(), f.data, f.data + f.captured_length);
        hal::UdpDatagram d;
        if (hal::extract_udp_ipv4(f.link_type, f.data, f.captured_length, d) == hal::UdpExtractResult::kOk &&
            decoder.decode(d.payload, d.payload_size, pkt) == Status::kOk) {
          const auto* pts = reinterpret_cast<const std::uint8_t*>(pkt.points);
          out.insert(out.end(), pts, pts + pkt.num_points * sizeof(hal::VelodynePoint));
        }
      }
      if (k == 0 && !ready) return;
    }
  };
  feed(file.data(), cut);
  for (std::size_t pos = cut; pos < file.size(); pos += chunk_after_cut)
    feed(file.data() + pos, std::min(chunk_after_cut, file.size() - pos));
  if (frames != nullptr) *frames = n_frames;
  return out;
}

void expect_split_invariant(const Bytes& file, std::size_t expected_frames, const char* name) {
  SCOPED_TRACE(name);
  std::size_t frames = 0;
  const Bytes whole = pipeline(file, file.size(), 1, &frames);
  ASSERT_EQ(frames, expected_frames);
  EXPECT_EQ(pipeline(file, 0, 1), whole) << "1-byte chunks";
  std::size_t bad = 0;
  for (std::size_t cut = 0; cut <= file.size(); ++cut)
    if (pipeline(file, cut, file.size()) != whole) ++bad;
  EXPECT_EQ(bad, 0u);
}

TEST(SplitInvariance, VelodynePcapPcapngAndSwappedOrder) {
  const Bytes full = test::read_binary(test::shared_data("velodyne-pcap-small/vlp16_lidarutils.pcap"));
  ASSERT_FALSE(full.empty()) << "missing shared data";
  auto recs = walk_pcap(full, 100000);
  // First four data packets + the first position packet.
  std::vector<test::PcapRecord> sel(recs.begin(), recs.begin() + 4);
  for (const auto& r : recs)
    if (r.frame.size() == 554) {
      sel.push_back(r);
      break;
    }
  ASSERT_EQ(sel.size(), 5u);
  expect_split_invariant(test::pcap_file(sel, false, false), 5, "pcap little-endian us");
  expect_split_invariant(test::pcap_file(sel, true, true), 5, "pcap big-endian ns");
  Bytes ng = test::cat({test::ng_shb(false), test::ng_idb(1, false, 6), test::ng_block(0xBAD, Bytes(9, 1), false)});
  for (const auto& r : sel) ng = test::cat({ng, test::ng_epb(0, std::uint64_t{r.sec} * 1000000u + r.frac, r.frame, false)});
  expect_split_invariant(ng, 5, "pcapng");
}

TEST(SplitInvariance, TruncatedPcapYieldsCompleteRecordsOnly) {
  const Bytes full = test::read_binary(test::shared_data("velodyne-pcap-small/hdl32e_lidarutils.pcap"));
  ASSERT_FALSE(full.empty()) << "missing shared data";
  const auto recs = walk_pcap(full, 4);
  const Bytes file = test::pcap_file(recs, false, false);
  std::vector<std::size_t> ends;
  std::size_t pos = 24;
  for (const auto& r : recs) ends.push_back(pos += 16 + r.frame.size());
  for (std::size_t t = 0; t <= file.size(); t += 7) {
    const Bytes cut(file.begin(), file.begin() + static_cast<long>(t));
    std::size_t frames = 0;
    pipeline(cut, cut.size(), 1, &frames);
    std::size_t complete = 0;
    for (std::size_t e : ends) complete += e <= t ? 1 : 0;
    ASSERT_EQ(frames, complete) << "truncated at " << t;
  }
}

Bytes xbus_stream() {
  const std::string md = test::read_text(test::shared_data("xsens-mti300-packets/mtmanager_packets.md"));
  Bytes s = {0x00, 0xFA, 0x13};  // garbage with a stray preamble
  std::size_t p = 0, n = 0;
  while ((p = md.find("## Raw Data", p)) != std::string::npos) {
    const std::size_t a = md.find("```", p) + 3;
    const std::size_t b = md.find("```", a);
    const Bytes payload = test::parse_hex(md.substr(a, b - a));
    Bytes f = {0xFA, 0xFF, 0x36, static_cast<std::uint8_t>(payload.size())};
    f.insert(f.end(), payload.begin(), payload.end());
    unsigned sum = 0;
    for (std::size_t i = 1; i < f.size(); ++i) sum += f[i];
    f.push_back(static_cast<std::uint8_t>(0x100 - (sum & 0xFF)));
    if (n == 2) {  // a corrupted copy of frame 3 (bad checksum) before the real one
      Bytes bad = f;
      bad[20] ^= 0x40;
      s.insert(s.end(), bad.begin(), bad.end());
    }
    s.insert(s.end(), f.begin(), f.end());
    s.insert(s.end(), {0xFA, 0xFF});  // a cut-off header between frames
    p = b;
    ++n;
  }
  s.insert(s.end(), 200, 0x00);  // idle line flushes any stray-preamble wait
  return s;
}

Bytes xbus_run(const Bytes& s, std::size_t cut, std::size_t chunk, std::size_t* frames) {
  static hal::XbusFramer<256> framer;
  framer.reset();
  Bytes out;
  std::size_t count = 0;
  auto feed = [&](const std::uint8_t* p, std::size_t n) {
    std::size_t used = 0;
    while (used < n) {
      hal::XbusFrame f;
      bool ready = false;
      used += framer.consume(p + used, n - used, f, ready);
      if (!ready) continue;
      ++count;
      out.insert(out.end(), f.data, f.data + f.size);
      hal::MtData2 m;
      hal::decode_mtdata2(f.data, f.size, m);
      const auto* q = reinterpret_cast<const std::uint8_t*>(&m);
      out.insert(out.end(), q, q + sizeof m);
    }
  };
  feed(s.data(), cut);
  for (std::size_t pos = cut; pos < s.size(); pos += chunk) feed(s.data() + pos, std::min(chunk, s.size() - pos));
  *frames = count;
  return out;
}

TEST(SplitInvariance, XsensGoldenStreamWithGarbage) {
  const Bytes s = xbus_stream();
  std::size_t frames = 0;
  const Bytes whole = xbus_run(s, s.size(), 1, &frames);
  ASSERT_EQ(frames, 6u);  // all six golden packets, the corrupted copy rejected
  EXPECT_EQ(xbus_run(s, 0, 1, &frames), whole);
  std::size_t bad = 0;
  for (std::size_t cut = 0; cut <= s.size(); ++cut)
    if (xbus_run(s, cut, s.size(), &frames) != whole) ++bad;
  EXPECT_EQ(bad, 0u);
}

}  // namespace

namespace {

// The same real Velodyne datagrams wrapped in every supported link layer
// (Ethernet with stacked VLAN tags, SLL, SLL2, raw IPv4, IPv4 options) in one
// pcapng with one interface per link type: the decoded points must equal
// those of the plain Ethernet capture.
TEST(LinkLayers, RealDatagramsThroughEveryLinkLayer) {
  const Bytes full = test::read_binary(test::shared_data("velodyne-pcap-small/vlp16_lidarutils.pcap"));
  ASSERT_FALSE(full.empty()) << "missing shared data";
  const auto recs = walk_pcap(full, 10);
  Bytes ng = test::cat({test::ng_shb(true), test::ng_idb(1, true), test::ng_idb(113, true), test::ng_idb(276, true),
                        test::ng_idb(101, true)});
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const Bytes& eth = recs[i].frame;
    const Bytes ip(eth.begin() + 14, eth.end());  // these captures carry untagged Ethernet II
    ASSERT_EQ(eth[12], 0x08);
    ASSERT_EQ(eth[13], 0x00);
    Bytes frame;
    std::uint32_t itf = static_cast<std::uint32_t>(i % 4);
    if (itf == 0) frame = test::ethernet(ip, {0x88A8, 0x8100});
    if (itf == 1) frame = test::sll(ip);
    if (itf == 2) frame = test::sll2(ip);
    if (itf == 3) frame = ip;
    ng = test::cat({ng, test::ng_epb(itf, std::uint64_t{recs[i].sec} * 1000000u + recs[i].frac, frame, true)});
  }
  // Compare what reaches the Velodyne decoder: port and decoded points.
  auto points_only = [](const Bytes& file) {
    static hal::CaptureReaderWithBuffer<2048> r;
    static hal::VelodyneDataDecoder dec;
    static hal::VelodyneDataPacket pkt;
    hal::LaserTable t;
    hal::build_laser_table(hal::VelodyneModel::kVlp16, hal::default_vlp16_calibration(), t);
    dec.init(t, hal::VelodyneDecoderConfig{});
    r.reset();
    Bytes out;
    std::size_t used = 0;
    while (used < file.size()) {
      hal::CapturedFrame f;
      bool ready = false;
      const std::size_t k = r.consume(file.data() + used, file.size() - used, f, ready);
      used += k;
      if (!ready) {
        if (k == 0) break;
        continue;
      }
      hal::UdpDatagram d;
      if (hal::extract_udp_ipv4(f.link_type, f.data, f.captured_length, d) != hal::UdpExtractResult::kOk) continue;
      out.push_back(static_cast<std::uint8_t>(d.dst_port));
      if (dec.decode(d.payload, d.payload_size, pkt) == Status::kOk) {
        const auto* p = reinterpret_cast<const std::uint8_t*>(pkt.points);
        out.insert(out.end(), p, p + pkt.num_points * sizeof(hal::VelodynePoint));
      }
    }
    return out;
  };
  const Bytes a = points_only(test::pcap_file(recs, false, false));
  const Bytes b = points_only(ng);
  EXPECT_GT(a.size(), 10u * 100u * sizeof(hal::VelodynePoint));
  EXPECT_EQ(a, b);
}

}  // namespace
