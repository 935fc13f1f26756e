// UDP/IPv4 payload out of a captured link-layer frame, walking the headers
// instead of assuming a fixed 42-byte offset (the ros-velodyne input.cc
// pitfall, docs/protocols.md 2.5): Ethernet II, stacked 802.1Q / 802.1ad
// VLAN tags, Linux cooked SLL (16-byte header) and SLL2 (20-byte header),
// raw IPv4; IPv4 header length from IHL; fragments are skipped.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"

namespace skyray::hal {

struct UdpDatagram {
  std::uint32_t src_ip = 0;   ///< host order, e.g. 192.168.1.201 = 0xC0A801C9
  std::uint32_t dst_ip = 0;
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::uint16_t vlan_tags = 0;  ///< number of VLAN tags walked
  /// IPv4 total length claimed more bytes than the frame holds, but the UDP
  /// datagram fitted in the captured bytes (seen on VLP-16 position packets).
  bool ip_length_exceeds_frame = false;
  const std::uint8_t* payload = nullptr;  ///< points into the frame
  std::size_t payload_size = 0;
};

enum class UdpExtractResult : std::uint8_t {
  kOk = 0,
  kNotIpv4,          ///< another ether type / link type (ARP, IPv6, ...)
  kNotUdp,           ///< IPv4 but another protocol
  kFragment,         ///< IPv4 fragment (MF set or offset != 0): skipped, never reassembled
  kTruncated,        ///< a header or the UDP payload extends past the captured bytes
  kMalformed,        ///< inconsistent lengths (IHL < 5, UDP length < 8, ...)
  kUnsupportedLink,  ///< link type not handled
};

/// Never reads past frame[0..size).
UdpExtractResult extract_udp_ipv4(std::uint32_t link_type, const std::uint8_t* frame, std::size_t size, UdpDatagram& out);

}  // namespace skyray::hal
