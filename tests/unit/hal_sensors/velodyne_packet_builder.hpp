// Synthetic Velodyne data packets for unit tests (layout of protocols.md 2.1).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace skyray::test {

struct VelodynePacketBuilder {
  std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(1206, 0);

  VelodynePacketBuilder(std::uint8_t return_mode, std::uint8_t product_id, std::uint32_t timestamp_us) {
    for (int b = 0; b < 12; ++b) {
      bytes[b * 100] = 0xFF;
      bytes[b * 100 + 1] = 0xEE;
    }
    put32(1200, timestamp_us);
    bytes[1204] = return_mode;
    bytes[1205] = product_id;
  }
  void put16(std::size_t at, std::uint16_t v) {
    bytes[at] = static_cast<std::uint8_t>(v);
    bytes[at + 1] = static_cast<std::uint8_t>(v >> 8);
  }
  void put32(std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  VelodynePacketBuilder& azimuth(int block, std::uint16_t cdeg) {
    put16(static_cast<std::size_t>(block) * 100 + 2, cdeg);
    return *this;
  }
  /// Block azimuths start + step * (block / per) (per = 2 for dual pairs).
  VelodynePacketBuilder& azimuths(std::uint16_t start, std::uint16_t step, int per = 1) {
    for (int b = 0; b < 12; ++b) azimuth(b, static_cast<std::uint16_t>((start + step * (b / per)) % 36000));
    return *this;
  }
  VelodynePacketBuilder& ret(int block, int j, std::uint16_t raw_2mm, std::uint8_t intensity) {
    const std::size_t at = static_cast<std::size_t>(block) * 100 + 4 + 3 * static_cast<std::size_t>(j);
    put16(at, raw_2mm);
    bytes[at + 2] = intensity;
    return *this;
  }
  VelodynePacketBuilder& fill_all(std::uint16_t raw_2mm, std::uint8_t intensity) {
    for (int b = 0; b < 12; ++b)
      for (int j = 0; j < 32; ++j) ret(b, j, raw_2mm, intensity);
    return *this;
  }
};

}  // namespace skyray::test
