#include "hal/xsens/mtdata2_writer.hpp"

#include <cstring>

#include "hal/xsens/xbus_framer.hpp"

namespace skyray::hal {
namespace {

// XDIs with the format bits cleared, as in mtdata2.cpp (xsdataidentifier.h).
constexpr std::uint16_t kXdiUtcTime = 0x1010;
constexpr std::uint16_t kXdiPacketCounter = 0x1020;
constexpr std::uint16_t kXdiSampleTimeFine = 0x1060;
constexpr std::uint16_t kXdiQuaternion = 0x2010;
constexpr std::uint16_t kXdiStatusWord = 0xE020;

}  // namespace

void MtData2Writer::u8(std::uint8_t v) {
  if (!ok_ || pos_ >= cap_) {
    ok_ = false;
    return;
  }
  out_[pos_++] = v;
}
void MtData2Writer::u16(std::uint16_t v) {
  u8(static_cast<std::uint8_t>(v >> 8));
  u8(static_cast<std::uint8_t>(v));
}
void MtData2Writer::u32(std::uint32_t v) {
  u16(static_cast<std::uint16_t>(v >> 16));
  u16(static_cast<std::uint16_t>(v));
}
void MtData2Writer::u64(std::uint64_t v) {
  u32(static_cast<std::uint32_t>(v >> 32));
  u32(static_cast<std::uint32_t>(v));
}

void MtData2Writer::header(std::uint16_t xdi, std::size_t size) {
  u16(xdi);
  u8(static_cast<std::uint8_t>(size));
}

void MtData2Writer::packet_counter(std::uint16_t counter) {
  header(kXdiPacketCounter, 2);
  u16(counter);
}

void MtData2Writer::sample_time_fine(std::uint32_t ticks_10khz) {
  header(kXdiSampleTimeFine, 4);
  u32(ticks_10khz);
}

void MtData2Writer::utc_time(const XsensUtcTime& utc) {
  header(kXdiUtcTime, 12);
  u32(utc.nanosecond);
  u16(utc.year);
  u8(utc.month);
  u8(utc.day);
  u8(utc.hour);
  u8(utc.minute);
  u8(utc.second);
  u8(utc.flags);
}

void MtData2Writer::quaternion(const double q[4], XsensPrecision precision, XsensCoordinates frame) {
  if (precision != XsensPrecision::kFloat32 && precision != XsensPrecision::kFloat64) {
    ok_ = false;  // fixed point is not written (no device default uses it for orientation)
    return;
  }
  const bool f64 = precision == XsensPrecision::kFloat64;
  const auto xdi = static_cast<std::uint16_t>(kXdiQuaternion | (static_cast<unsigned>(frame) << 2) |
                                              static_cast<unsigned>(precision));
  header(xdi, f64 ? 32 : 16);
  for (int i = 0; i < 4; ++i) {
    if (f64) {
      std::uint64_t bits;
      std::memcpy(&bits, &q[i], sizeof bits);
      u64(bits);
    } else {
      const float f = static_cast<float>(q[i]);
      std::uint32_t bits;
      std::memcpy(&bits, &f, sizeof bits);
      u32(bits);
    }
  }
}

void MtData2Writer::status_word(std::uint32_t word) {
  header(kXdiStatusWord, 4);
  u32(word);
}

Result<std::size_t> write_xbus_frame(std::uint8_t bus_id, std::uint8_t message_id, const std::uint8_t* data,
                                     std::size_t size, std::uint8_t* out, std::size_t capacity) {
  const bool extended = size >= kXbusExtendedLength;
  const std::size_t total = size + (extended ? 7 : 5);
  if (size > kXbusMaxDataBytes || total > capacity || (data == nullptr && size != 0)) return Status::kCapacityExceeded;
  std::size_t p = 0;
  out[p++] = kXbusPreamble;
  out[p++] = bus_id;
  out[p++] = message_id;
  if (extended) {
    out[p++] = kXbusExtendedLength;
    out[p++] = static_cast<std::uint8_t>(size >> 8);
    out[p++] = static_cast<std::uint8_t>(size);
  } else {
    out[p++] = static_cast<std::uint8_t>(size);
  }
  for (std::size_t i = 0; i < size; ++i) out[p++] = data[i];
  // The checksum makes BID..CS sum to zero modulo 256 (preamble excluded).
  unsigned sum = 0;
  for (std::size_t i = 1; i < p; ++i) sum += out[i];
  out[p++] = static_cast<std::uint8_t>(0x100u - (sum & 0xFFu));
  return p;
}

}  // namespace skyray::hal
