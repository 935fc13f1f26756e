#include "hal/pcap/udp_extractor.hpp"

#include "hal/common/byte_reader.hpp"
#include "hal/pcap/capture_reader.hpp"

namespace skyray::hal {
namespace {

constexpr std::uint16_t kEtherTypeIpv4 = 0x0800;
constexpr std::uint16_t kEtherTypeVlan = 0x8100;      // 802.1Q
constexpr std::uint16_t kEtherTypeQinQ = 0x88A8;      // 802.1ad
constexpr std::uint16_t kEtherTypeQinQOld = 0x9100;   // pre-standard stacked tag
constexpr std::uint8_t kIpProtoUdp = 17;
constexpr std::size_t kMaxVlanTags = 8;

UdpExtractResult parse_ipv4_udp(ByteReader& r, UdpDatagram& out) {
  const std::size_t ip_start = r.offset();
  if (!r.can_read(20)) return UdpExtractResult::kTruncated;
  const std::uint8_t ver_ihl = r.u8();
  if ((ver_ihl >> 4) != 4) return UdpExtractResult::kNotIpv4;
  const std::size_t ihl_bytes = static_cast<std::size_t>(ver_ihl & 0x0Fu) * 4u;
  if (ihl_bytes < 20) return UdpExtractResult::kMalformed;
  r.u8();  // DSCP/ECN
  const std::uint16_t total_length = r.u16();
  r.u16();  // identification
  const std::uint16_t flags_frag = r.u16();
  r.u8();  // TTL
  const std::uint8_t proto = r.u8();
  r.u16();  // header checksum (not verified: captures often hold offloaded zero sums)
  out.src_ip = r.u32();
  out.dst_ip = r.u32();
  if (total_length < ihl_bytes) return UdpExtractResult::kMalformed;
  // More-fragments bit or a non-zero offset: part of a fragmented datagram.
  if ((flags_frag & 0x2000u) != 0 || (flags_frag & 0x1FFFu) != 0) return UdpExtractResult::kFragment;
  if (proto != kIpProtoUdp) return UdpExtractResult::kNotUdp;
  // Use the IP total length, not the frame length (Ethernet pads short
  // frames). Some VLP-16 firmware sends position packets whose IPv4 total
  // length (1234) exceeds the 540 bytes actually on the wire
  // (velodyne-pcap-small): then the UDP length must fit in what is there.
  if (!r.seek(ip_start)) return UdpExtractResult::kTruncated;
  std::size_t ip_bytes = total_length;
  if (!r.can_read(total_length)) {
    ip_bytes = r.remaining();
    out.ip_length_exceeds_frame = true;
  }
  if (!r.skip(ihl_bytes)) return UdpExtractResult::kTruncated;
  if (!r.can_read(8)) return UdpExtractResult::kTruncated;
  out.src_port = r.u16();
  out.dst_port = r.u16();
  const std::uint16_t udp_length = r.u16();
  r.u16();  // checksum
  if (udp_length < 8) return UdpExtractResult::kMalformed;
  if (udp_length > ip_bytes - ihl_bytes) {
    return out.ip_length_exceeds_frame ? UdpExtractResult::kTruncated : UdpExtractResult::kMalformed;
  }
  out.payload_size = static_cast<std::size_t>(udp_length) - 8u;
  return UdpExtractResult::kOk;
}

}  // namespace

UdpExtractResult extract_udp_ipv4(std::uint32_t link_type, const std::uint8_t* frame, std::size_t size, UdpDatagram& out) {
  out = UdpDatagram{};
  if (frame == nullptr) return UdpExtractResult::kTruncated;
  ByteReader r(frame, size, Endian::kBig);  // network byte order
  std::uint16_t ether_type = 0;
  switch (link_type) {
    case kLinkTypeEthernet:
      if (!r.skip(12)) return UdpExtractResult::kTruncated;  // dst + src MAC
      ether_type = r.u16();
      break;
    case kLinkTypeLinuxSll:
      // packet type, ARPHRD, address length, 8 address bytes, protocol.
      if (!r.skip(14)) return UdpExtractResult::kTruncated;
      ether_type = r.u16();
      break;
    case kLinkTypeLinuxSll2:
      // protocol, reserved, interface index, ARPHRD, packet type, address length, 8 address bytes.
      ether_type = r.u16();
      if (!r.skip(18)) return UdpExtractResult::kTruncated;
      break;
    case kLinkTypeRaw:
    case kLinkTypeIpv4:
      ether_type = kEtherTypeIpv4;
      break;
    default:
      return UdpExtractResult::kUnsupportedLink;
  }
  if (!r.ok()) return UdpExtractResult::kTruncated;
  while (ether_type == kEtherTypeVlan || ether_type == kEtherTypeQinQ || ether_type == kEtherTypeQinQOld) {
    if (out.vlan_tags == kMaxVlanTags) return UdpExtractResult::kMalformed;
    r.u16();  // TCI
    ether_type = r.u16();
    if (!r.ok()) return UdpExtractResult::kTruncated;
    ++out.vlan_tags;
  }
  if (ether_type != kEtherTypeIpv4) return UdpExtractResult::kNotIpv4;
  const UdpExtractResult res = parse_ipv4_udp(r, out);
  if (res != UdpExtractResult::kOk) {
    out.payload_size = 0;
    return res;
  }
  out.payload = frame + r.offset();
  return UdpExtractResult::kOk;
}

}  // namespace skyray::hal
