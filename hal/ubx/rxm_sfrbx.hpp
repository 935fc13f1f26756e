// UBX-RXM-SFRBX (0x02 0x13): one broadcast navigation subframe / page / string.
// Payload (docs/protocols.md 1.3): gnssId U1 | svId U1 | sigId U1 (reserved
// before version 2) | freqId U1 | numWords U1 | chn U1 | version U1 |
// reserved U1 | dwrd U4[numWords]. Bits inside each dwrd are in over-the-air
// order, MSB first; how many of the 32 bits carry data depends on the signal
// (GPS LNAV: 30 LSBs, parity already checked; BDS D1/D2: 30 LSBs with parity;
// Galileo I/NAV: all 32).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/result.hpp"
#include "core/common/status.hpp"

namespace skyray::hal {

/// Largest numWords kept (GPS/BDS 10, Galileo E1-B 8 or 9, GLONASS 4; L5/L2C/E6 up to 16).
constexpr int kMaxSfrbxWords = 16;
constexpr std::size_t kSfrbxHeaderBytes = 8;

struct SfrbxMessage {
  std::uint8_t gnss_id = 0;
  std::uint8_t sv_id = 0;
  std::uint8_t sig_id = 0;  ///< trust only if version >= 2
  std::uint8_t freq_id = 0;
  std::uint8_t num_words = 0;
  std::uint8_t chn = 0;
  std::uint8_t version = 0;
  std::uint32_t words[kMaxSfrbxWords] = {};
};

/// kMalformed if the payload is shorter than 8 + 4 * numWords,
/// kCapacityExceeded if numWords > kMaxSfrbxWords.
Status decode_rxm_sfrbx(const std::uint8_t* payload, std::size_t length, SfrbxMessage* out);
Result<std::size_t> encode_rxm_sfrbx(const SfrbxMessage& msg, std::uint8_t* out, std::size_t capacity);

}  // namespace skyray::hal
