// Per-satellite verdict of the pipeline (docs/cli.md sats.csv `class`).
#pragma once
#include <cstdint>

namespace skyray {

enum class SatClass : std::uint8_t {
  kLos,             ///< the ray crossed observed map space without a block
  kLosDefault,      ///< LOS only because the ray starts above everything the map holds
  kNlosCorrected,   ///< blocked, reflector found: pseudorange corrected by the delay (eq. 6)
  kNlosDeweighted,  ///< blocked, no usable reflector: weight x K_w (eq. 11)
  kBelowMask,
  kNoEphemeris,
};

constexpr const char* sat_class_name(SatClass c) {
  switch (c) {
    case SatClass::kLos: return "LOS";
    case SatClass::kLosDefault: return "LOS_DEFAULT";
    case SatClass::kNlosCorrected: return "NLOS_CORRECTED";
    case SatClass::kNlosDeweighted: return "NLOS_DEWEIGHTED";
    case SatClass::kBelowMask: return "BELOW_MASK";
    case SatClass::kNoEphemeris: return "NO_EPHEMERIS";
  }
  return "?";
}

constexpr bool is_nlos(SatClass c) { return c == SatClass::kNlosCorrected || c == SatClass::kNlosDeweighted; }

}  // namespace skyray
