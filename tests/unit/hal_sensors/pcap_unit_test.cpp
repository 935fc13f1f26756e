// Unit tests of the pcap/pcapng reader and the UDP extractor on synthetic
// captures built byte by byte from the format descriptions (pcap-savefile(5),
// draft-ietf-opsawg-pcapng), with hand-computed timestamps.
#include <gtest/gtest.h>

#include <vector>

#include "hal/pcap/capture_reader.hpp"
#include "hal/pcap/udp_extractor.hpp"
#include "tests/unit/hal_sensors/capture_builder.hpp"

namespace {

using namespace skyray;
using namespace skyray::test;

struct Got {
  std::uint64_t ts_ns;
  bool has_ts;
  std::uint32_t link, itf, caplen, origlen;
  Bytes data;
};

std::vector<Got> read_all(hal::CaptureReader& r, const Bytes& file, std::size_t chunk = 1 << 20) {
  std::vector<Got> out;
  for (std::size_t pos = 0; pos < file.size();) {
    const std::size_t n = std::min(chunk, file.size() - pos);
    std::size_t used = 0;
    while (used < n) {
      hal::CapturedFrame f;
      bool ready = false;
      const std::size_t k = r.consume(file.data() + pos + used, n - used, f, ready);
      used += k;
      if (ready) out.push_back({f.timestamp_ns, f.has_timestamp, f.link_type, f.interface_id, f.captured_length,
                                f.original_length, Bytes(f.data, f.data + f.captured_length)});
      if (k == 0 && !ready) return out;
    }
    pos += n;
  }
  return out;
}

const Bytes kPayload = {1, 2, 3, 4, 5, 6, 7};

TEST(PcapReader, ClassicBothByteOrdersMicroAndNano) {
  const Bytes frame = ethernet(ipv4_udp(2368, 2368, kPayload));
  for (bool big : {false, true}) {
    for (bool nanos : {false, true}) {
      SCOPED_TRACE(std::string(big ? "big" : "little") + (nanos ? " ns" : " us"));
      const Bytes file = pcap_file({{1415644617u, 383637u, frame}, {1415644618u, 999999u, frame}}, big, nanos);
      hal::CaptureReaderWithBuffer<2048> r;
      const auto got = read_all(r, file);
      ASSERT_EQ(got.size(), 2u);
      EXPECT_EQ(r.status(), Status::kOk);
      EXPECT_EQ(r.format(), hal::CaptureFormat::kPcap);
      EXPECT_TRUE(r.at_boundary());
      EXPECT_EQ(got[0].ts_ns, 1415644617ull * 1000000000ull + (nanos ? 383637ull : 383637000ull));
      EXPECT_EQ(got[1].link, hal::kLinkTypeEthernet);
      EXPECT_EQ(got[1].data, frame);
    }
  }
}

TEST(PcapReader, BadMagicTruncatedAndImpossibleLength) {
  hal::CaptureReaderWithBuffer<256> r;
  Bytes junk = {'G', 'I', 'F', '8', '9', 'a', 0, 0};
  EXPECT_TRUE(read_all(r, junk).empty());
  EXPECT_EQ(r.status(), Status::kMalformed);

  const Bytes frame = ethernet(ipv4_udp(1, 2, kPayload));
  Bytes file = pcap_file({{1, 0, frame}}, false, false);
  file.resize(file.size() - 3);  // record cut short
  r.reset();
  EXPECT_TRUE(read_all(r, file).empty());
  EXPECT_EQ(r.status(), Status::kOk);
  EXPECT_FALSE(r.at_boundary());  // the caller can tell a truncated file

  Bytes bad = pcap_file({{1, 0, frame}}, false, false);
  bad[24 + 8] = 0xFF;  // incl_len = 0xFF.. well above any snaplen
  bad[24 + 11] = 0x7F;
  r.reset();
  EXPECT_TRUE(read_all(r, bad).empty());
  EXPECT_EQ(r.status(), Status::kMalformed);

  Bytes frac = pcap_file({{1, 1000000u, frame}}, false, false);  // us field out of range
  r.reset();
  EXPECT_TRUE(read_all(r, frac).empty());
  EXPECT_EQ(r.status(), Status::kMalformed);
}

TEST(PcapReader, OversizeRecordSkippedAndCounted) {
  const Bytes small = ethernet(ipv4_udp(1, 2, kPayload));
  const Bytes big = ethernet(ipv4_udp(1, 2, Bytes(300, 9)));
  const Bytes file = pcap_file({{1, 0, big}, {2, 0, small}}, false, false);
  hal::CaptureReaderWithBuffer<128> r;
  const auto got = read_all(r, file, 7);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data, small);
  EXPECT_EQ(r.counters().oversize_skipped, 1u);
  EXPECT_EQ(r.status(), Status::kOk);
}

TEST(PcapngReader, InterfacesResolutionsSpbUnknownBlocksBothOrders) {
  const Bytes eth = ethernet(ipv4_udp(2368, 2368, kPayload));
  const Bytes cooked = sll(ipv4_udp(8308, 8308, kPayload));
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big-endian section" : "little-endian section");
    const Bytes file = cat({ng_shb(big), ng_idb(1, big), ng_idb(113, big, 9), ng_idb(1, big, 0x80 | 10),
                            ng_block(0x00000BAD, Bytes(10, 0x55), big),  // unknown type: skipped
                            ng_epb(0, 1500000000123456ull, eth, big),   // us
                            ng_epb(1, 1500000000123456789ull, cooked, big),  // ns
                            ng_epb(2, (1500000000ull << 10) + 512, eth, big),  // 2^-10 s: +0.5 s
                            ng_spb(eth, big), ng_epb(7, 0, eth, big)});  // undeclared interface
    hal::CaptureReaderWithBuffer<512> r;
    const auto got = read_all(r, file, 5);
    EXPECT_EQ(r.status(), Status::kOk);
    EXPECT_EQ(r.format(), hal::CaptureFormat::kPcapng);
    ASSERT_EQ(got.size(), 4u);
    EXPECT_EQ(got[0].ts_ns, 1500000000123456000ull);
    EXPECT_EQ(got[0].link, 1u);
    EXPECT_EQ(got[1].ts_ns, 1500000000123456789ull);
    EXPECT_EQ(got[1].link, 113u);
    EXPECT_EQ(got[1].itf, 1u);
    EXPECT_EQ(got[1].data, cooked);
    EXPECT_EQ(got[2].ts_ns, 1500000000500000000ull);
    EXPECT_FALSE(got[3].has_ts);
    EXPECT_EQ(got[3].data, eth);
    EXPECT_EQ(r.counters().blocks_skipped, 1u);
    EXPECT_EQ(r.counters().bad_interface, 1u);
  }
}

TEST(PcapngReader, NewSectionResetsInterfacesAndTrailerMismatchIsError) {
  const Bytes eth = ethernet(ipv4_udp(1, 2, kPayload));
  // Second section is big-endian and declares one SLL2 interface.
  const Bytes file = cat({ng_shb(false), ng_idb(1, false), ng_epb(0, 5, eth, false), ng_shb(true),
                          ng_idb(276, true), ng_epb(0, 6, sll2(ipv4_udp(1, 2, kPayload)), true)});
  hal::CaptureReaderWithBuffer<512> r;
  auto got = read_all(r, file, 1);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].link, 276u);
  EXPECT_EQ(r.counters().sections, 2u);

  Bytes bad = cat({ng_shb(false), ng_idb(1, false), ng_epb(0, 5, eth, false)});
  bad[bad.size() - 4] ^= 0x04;  // trailing length differs from the leading one
  r.reset();
  got = read_all(r, bad);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(r.status(), Status::kMalformed);

  Bytes odd = cat({ng_shb(false), ng_idb(1, false)});
  odd.push_back(6);  // block length not a multiple of 4
  odd.insert(odd.end(), {0, 0, 0, 13, 0, 0, 0});
  r.reset();
  read_all(r, odd);
  EXPECT_EQ(r.status(), Status::kMalformed);
}

TEST(UdpExtractor, WalksHeadersInsteadOfFixedOffset) {
  hal::UdpDatagram d;
  const Bytes ip = ipv4_udp(2368, 2369, kPayload);
  const struct {
    const char* name;
    std::uint32_t link;
    Bytes frame;
    std::uint16_t tags;
  } cases[] = {
      {"ethernet", 1, ethernet(ip), 0},
      {"802.1Q", 1, ethernet(ip, {0x8100}), 1},
      {"QinQ stacked", 1, ethernet(ip, {0x88A8, 0x8100}), 2},
      {"IP options", 1, ethernet(ipv4_udp(2368, 2369, kPayload, 7)), 0},
      {"SLL", 113, sll(ip), 0},
      {"SLL2", 276, sll2(ip), 0},
      {"raw IPv4", 101, ip, 0},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(hal::extract_udp_ipv4(c.link, c.frame.data(), c.frame.size(), d), hal::UdpExtractResult::kOk);
    EXPECT_EQ(d.src_port, 2368);
    EXPECT_EQ(d.dst_port, 2369);
    EXPECT_EQ(d.src_ip, 0xC0A801C9u);
    EXPECT_EQ(d.vlan_tags, c.tags);
    EXPECT_EQ(Bytes(d.payload, d.payload + d.payload_size), kPayload);
  }
  // Ethernet padding after the datagram is not payload.
  Bytes padded = ethernet(ip);
  padded.resize(padded.size() + 12, 0);
  ASSERT_EQ(hal::extract_udp_ipv4(1, padded.data(), padded.size(), d), hal::UdpExtractResult::kOk);
  EXPECT_EQ(d.payload_size, kPayload.size());
}

TEST(UdpExtractor, RejectsFragmentsOtherProtocolsAndTruncation) {
  hal::UdpDatagram d;
  Bytes mf = ethernet(ipv4_udp(1, 2, kPayload, 5, 0x2000));      // more fragments
  Bytes off = ethernet(ipv4_udp(1, 2, kPayload, 5, 0x0010));     // offset 128 bytes
  Bytes tcp = ethernet(ipv4_udp(1, 2, kPayload, 5, 0x4000, 6));
  EXPECT_EQ(hal::extract_udp_ipv4(1, mf.data(), mf.size(), d), hal::UdpExtractResult::kFragment);
  EXPECT_EQ(hal::extract_udp_ipv4(1, off.data(), off.size(), d), hal::UdpExtractResult::kFragment);
  EXPECT_EQ(hal::extract_udp_ipv4(1, tcp.data(), tcp.size(), d), hal::UdpExtractResult::kNotUdp);
  Bytes arp(14, 0);
  arp[12] = 0x08;
  arp[13] = 0x06;
  EXPECT_EQ(hal::extract_udp_ipv4(1, arp.data(), arp.size(), d), hal::UdpExtractResult::kNotIpv4);
  EXPECT_EQ(hal::extract_udp_ipv4(147, arp.data(), arp.size(), d), hal::UdpExtractResult::kUnsupportedLink);
  const Bytes full = ethernet(ipv4_udp(1, 2, Bytes(100, 1)));
  for (std::size_t cut = 0; cut < full.size(); ++cut) {  // snaplen-cut frames: never OK, never past the end
    EXPECT_NE(hal::extract_udp_ipv4(1, full.data(), cut, d), hal::UdpExtractResult::kOk) << cut;
  }
  Bytes ihl = ethernet(ipv4_udp(1, 2, kPayload));
  ihl[14] = 0x44;  // IHL 4 words < 5
  EXPECT_EQ(hal::extract_udp_ipv4(1, ihl.data(), ihl.size(), d), hal::UdpExtractResult::kMalformed);
  Bytes udplen = ethernet(ipv4_udp(1, 2, kPayload));
  udplen[14 + 20 + 4] = 0;
  udplen[14 + 20 + 5] = 4;  // UDP length 4 < 8
  EXPECT_EQ(hal::extract_udp_ipv4(1, udplen.data(), udplen.size(), d), hal::UdpExtractResult::kMalformed);
}

TEST(UdpExtractor, IpTotalLengthOverstatingFrame) {
  // VLP-16 position packets in velodyne-pcap-small claim an IPv4 total length
  // of 1234 on a 540-byte datagram; the UDP length (520) is right.
  Bytes f = ethernet(ipv4_udp(8308, 8308, Bytes(512, 0)));
  f[16] = 0x04;
  f[17] = 0xD2;
  hal::UdpDatagram d;
  ASSERT_EQ(hal::extract_udp_ipv4(1, f.data(), f.size(), d), hal::UdpExtractResult::kOk);
  EXPECT_EQ(d.payload_size, 512u);
  EXPECT_TRUE(d.ip_length_exceeds_frame);
  f.resize(f.size() - 1);  // now the UDP datagram does not fit either
  EXPECT_EQ(hal::extract_udp_ipv4(1, f.data(), f.size(), d), hal::UdpExtractResult::kTruncated);
}

TEST(PcapReader, CapturedShorterThanOriginal) {
  const Bytes frame = ethernet(ipv4_udp(1, 2, Bytes(200, 1)));
  const Bytes cut(frame.begin(), frame.begin() + 64);
  const Bytes file = pcap_file({{1, 0, cut, static_cast<std::uint32_t>(frame.size())}}, false, false, 1, 64);
  hal::CaptureReaderWithBuffer<256> r;
  const auto got = read_all(r, file);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].caplen, 64u);
  EXPECT_EQ(got[0].origlen, frame.size());
  hal::UdpDatagram d;
  EXPECT_EQ(hal::extract_udp_ipv4(1, got[0].data.data(), got[0].caplen, d), hal::UdpExtractResult::kTruncated);
}

}  // namespace
