// Synthetic capture files (pcap / pcapng) and link-layer frames for tests.
#pragma once
#include <cstdint>
#include <vector>

namespace skyray::test {

using Bytes = std::vector<std::uint8_t>;

inline void put(Bytes& b, std::uint64_t v, int n, bool big) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * (big ? n - 1 - i : i))));
}

/// IPv4 + UDP datagram (network byte order). ihl_words >= 5; extra words are options.
inline Bytes ipv4_udp(std::uint16_t src_port, std::uint16_t dst_port, const Bytes& payload, int ihl_words = 5,
                      std::uint16_t flags_frag = 0x4000, std::uint8_t proto = 17) {
  Bytes b;
  const std::size_t total = static_cast<std::size_t>(ihl_words) * 4 + 8 + payload.size();
  b.push_back(static_cast<std::uint8_t>(0x40 | ihl_words));
  b.push_back(0);
  put(b, total, 2, true);
  put(b, 0x1234, 2, true);
  put(b, flags_frag, 2, true);
  b.push_back(64);
  b.push_back(proto);
  put(b, 0, 2, true);
  put(b, 0xC0A801C9, 4, true);  // 192.168.1.201
  put(b, 0xFFFFFFFF, 4, true);
  for (int i = 5; i < ihl_words; ++i) put(b, 0x01010101, 4, true);  // NOP options
  put(b, src_port, 2, true);
  put(b, dst_port, 2, true);
  put(b, 8 + payload.size(), 2, true);
  put(b, 0, 2, true);
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}

inline Bytes ethernet(const Bytes& ip, std::vector<std::uint16_t> vlan_tpids = {}) {
  Bytes b(12, 0xAB);
  for (std::uint16_t tpid : vlan_tpids) {
    put(b, tpid, 2, true);
    put(b, 0x0064, 2, true);  // VLAN 100
  }
  put(b, 0x0800, 2, true);
  b.insert(b.end(), ip.begin(), ip.end());
  return b;
}

inline Bytes sll(const Bytes& ip) {
  Bytes b;
  put(b, 0, 2, true);       // packet type: to us
  put(b, 1, 2, true);       // ARPHRD_ETHER
  put(b, 6, 2, true);       // address length
  for (int i = 0; i < 8; ++i) b.push_back(0x11);
  put(b, 0x0800, 2, true);  // protocol
  b.insert(b.end(), ip.begin(), ip.end());
  return b;
}

inline Bytes sll2(const Bytes& ip) {
  Bytes b;
  put(b, 0x0800, 2, true);  // protocol
  put(b, 0, 2, true);       // reserved
  put(b, 3, 4, true);       // interface index
  put(b, 1, 2, true);       // ARPHRD_ETHER
  b.push_back(0);           // packet type
  b.push_back(6);           // address length
  for (int i = 0; i < 8; ++i) b.push_back(0x22);
  b.insert(b.end(), ip.begin(), ip.end());
  return b;
}

struct PcapRecord {
  std::uint32_t sec, frac;
  Bytes frame;
  std::uint32_t orig_len = 0;  ///< 0: same as captured
};

inline Bytes pcap_file(const std::vector<PcapRecord>& recs, bool big, bool nanos, std::uint32_t link = 1,
                       std::uint32_t snaplen = 65535) {
  Bytes b;
  put(b, nanos ? 0xA1B23C4D : 0xA1B2C3D4, 4, big);
  put(b, 2, 2, big);
  put(b, 4, 2, big);
  put(b, 0, 4, big);
  put(b, 0, 4, big);
  put(b, snaplen, 4, big);
  put(b, link, 4, big);
  for (const auto& r : recs) {
    put(b, r.sec, 4, big);
    put(b, r.frac, 4, big);
    put(b, r.frame.size(), 4, big);
    put(b, r.orig_len ? r.orig_len : r.frame.size(), 4, big);
    b.insert(b.end(), r.frame.begin(), r.frame.end());
  }
  return b;
}

/// pcapng block: type, total length, body (padded to 4), total length.
inline Bytes ng_block(std::uint32_t type, const Bytes& body, bool big) {
  Bytes b;
  const std::size_t padded = (body.size() + 3) & ~static_cast<std::size_t>(3);
  const std::size_t total = 12 + padded;
  put(b, type, 4, big);
  put(b, total, 4, big);
  b.insert(b.end(), body.begin(), body.end());
  b.resize(8 + padded, 0);
  put(b, total, 4, big);
  return b;
}

inline Bytes ng_shb(bool big) {
  Bytes body;
  put(body, 0x1A2B3C4D, 4, big);
  put(body, 1, 2, big);
  put(body, 0, 2, big);
  put(body, 0xFFFFFFFFFFFFFFFFull, 8, big);
  return ng_block(0x0A0D0D0A, body, big);
}

/// tsresol < 0: no if_tsresol option (microseconds).
inline Bytes ng_idb(std::uint16_t link, bool big, int tsresol = -1, std::uint32_t snaplen = 0) {
  Bytes body;
  put(body, link, 2, big);
  put(body, 0, 2, big);
  put(body, snaplen, 4, big);
  put(body, 2, 2, big);  // if_name "e0" first: options before tsresol must be skipped
  put(body, 2, 2, big);
  body.push_back('e');
  body.push_back('0');
  body.push_back(0);
  body.push_back(0);
  if (tsresol >= 0) {
    put(body, 9, 2, big);
    put(body, 1, 2, big);
    body.push_back(static_cast<std::uint8_t>(tsresol));
    body.push_back(0);
    body.push_back(0);
    body.push_back(0);
  }
  put(body, 0, 4, big);  // opt_endofopt
  return ng_block(1, body, big);
}

inline Bytes ng_epb(std::uint32_t if_id, std::uint64_t ts, const Bytes& frame, bool big, std::uint32_t orig = 0) {
  Bytes body;
  put(body, if_id, 4, big);
  put(body, ts >> 32, 4, big);
  put(body, ts & 0xFFFFFFFFu, 4, big);
  put(body, frame.size(), 4, big);
  put(body, orig ? orig : frame.size(), 4, big);
  body.insert(body.end(), frame.begin(), frame.end());
  return ng_block(6, body, big);
}

inline Bytes ng_spb(const Bytes& frame, bool big) {
  Bytes body;
  put(body, frame.size(), 4, big);
  body.insert(body.end(), frame.begin(), frame.end());
  return ng_block(3, body, big);
}

inline Bytes cat(std::vector<Bytes> parts) {
  Bytes b;
  for (auto& p : parts) b.insert(b.end(), p.begin(), p.end());
  return b;
}

}  // namespace skyray::test
