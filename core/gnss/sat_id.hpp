// Satellite identity: constellation + PRN (slot number for GLONASS).
#pragma once
#include <cstdint>

namespace skyray {

enum class GnssSystem : std::uint8_t { kNone = 0, kGps, kGlonass, kGalileo, kBeidou, kQzss, kSbas, kNavic };

/// Bit mask of systems, e.g. kMaskGps | kMaskBeidou.
using SystemMask = std::uint8_t;
constexpr SystemMask system_bit(GnssSystem s) {
  return static_cast<SystemMask>(s == GnssSystem::kNone ? 0u : 1u << (static_cast<unsigned>(s) - 1u));
}
constexpr SystemMask kMaskAllSystems = 0x7F;

struct SatId {
  GnssSystem sys = GnssSystem::kNone;
  std::uint8_t prn = 0;  ///< GPS 1-32, GLO 1-27 (slot), GAL 1-36, BDS 1-63, QZS 1-10 (=PRN-192), SBS 120-158, IRN 1-14

  bool valid() const;
  bool operator==(const SatId& o) const { return sys == o.sys && prn == o.prn; }
  bool operator!=(const SatId& o) const { return !(*this == o); }
  /// Dense index in [0, kMaxSatellites) for per-satellite tables; -1 if invalid.
  int index() const;
  /// RINEX 3 name ("G05", "C12", "J01" for PRN 193, "S20" for PRN 120).
  void to_rinex(char out[4]) const;
};

constexpr int kMaxSatGps = 32, kMaxSatGlo = 27, kMaxSatGal = 36, kMaxSatBds = 63, kMaxSatQzs = 10,
              kMaxSatSbs = 39, kMaxSatIrn = 14;
constexpr int kMaxSatellites =
    kMaxSatGps + kMaxSatGlo + kMaxSatGal + kMaxSatBds + kMaxSatQzs + kMaxSatSbs + kMaxSatIrn;

/// Inverse of SatId::index().
SatId sat_from_index(int index);
/// RINEX system letter to system ('G','R','E','C','J','S','I'); kNone otherwise.
GnssSystem system_from_letter(char c);
char system_letter(GnssSystem s);
/// System letters, optionally separated by commas or spaces ("G,C,E", "GCE") -> mask.
/// False (mask 0) on an unknown letter or an empty list. text must be NUL-terminated.
bool parse_system_letters(const char* text, SystemMask* mask);
/// Parse "G05"/"G 5"/"C12"; RINEX 2 files may omit the letter (then GPS).
bool parse_sat_id(const char* text, int len, SatId* out);

}  // namespace skyray
