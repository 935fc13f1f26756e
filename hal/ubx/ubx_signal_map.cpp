#include "hal/ubx/ubx_signal_map.hpp"

namespace skyray::hal {
namespace {
constexpr SignalCode code(char band, char attr) {
  SignalCode c;
  c.band = band;
  c.attr = attr;
  return c;
}
}  // namespace

GnssSystem ubx_system(std::uint8_t gnss_id) {
  switch (gnss_id) {
    case 0: return GnssSystem::kGps;
    case 1: return GnssSystem::kSbas;
    case 2: return GnssSystem::kGalileo;
    case 3: return GnssSystem::kBeidou;
    case 5: return GnssSystem::kQzss;
    case 6: return GnssSystem::kGlonass;
    case 7: return GnssSystem::kNavic;
    default: return GnssSystem::kNone;
  }
}

SatId ubx_satellite(std::uint8_t gnss_id, std::uint8_t sv_id) {
  SatId s;
  s.sys = ubx_system(gnss_id);
  s.prn = sv_id;
  if (!s.valid()) return SatId{};
  return s;
}

SignalCode ubx_signal_code(std::uint8_t gnss_id, std::uint8_t sig_id, std::uint8_t rawx_version) {
  const GnssSystem sys = ubx_system(gnss_id);
  if (rawx_version == 0) {
    if (sys == GnssSystem::kNone) return SignalCode{};
    return sys == GnssSystem::kBeidou ? code('2', 'I') : sys == GnssSystem::kGalileo ? code('1', 'X') : code('1', 'C');
  }
  switch (sys) {
    case GnssSystem::kGps:
      switch (sig_id) {
        case 0: return code('1', 'C');  // L1C/A
        case 3: return code('2', 'L');  // L2 CL
        case 4: return code('2', 'S');  // L2 CM
        case 6: return code('5', 'I');  // L5 I
        case 7: return code('5', 'Q');  // L5 Q
        default: return SignalCode{};
      }
    case GnssSystem::kSbas: return sig_id == 0 ? code('1', 'C') : SignalCode{};
    case GnssSystem::kGalileo:
      switch (sig_id) {
        case 0: return code('1', 'C');  // E1 C (pilot)
        case 1: return code('1', 'B');  // E1 B (data)
        case 3: return code('5', 'I');  // E5a I
        case 4: return code('5', 'Q');  // E5a Q
        case 5: return code('7', 'I');  // E5b I
        case 6: return code('7', 'Q');  // E5b Q
        default: return SignalCode{};
      }
    case GnssSystem::kBeidou:
      switch (sig_id) {
        case 0:                         // B1I D1
        case 1: return code('2', 'I');  // B1I D2 (RINEX 3.02+ puts B1I in band 2)
        case 2:                         // B2I D1
        case 3: return code('7', 'I');  // B2I D2
        default: return SignalCode{};
      }
    case GnssSystem::kQzss:
      switch (sig_id) {
        case 0: return code('1', 'C');  // L1C/A
        case 1: return code('1', 'Z');  // L1S (SAIF)
        case 4: return code('2', 'S');  // L2 CM
        case 5: return code('2', 'L');  // L2 CL
        case 8: return code('5', 'I');  // L5 I
        case 9: return code('5', 'Q');  // L5 Q
        default: return SignalCode{};
      }
    case GnssSystem::kGlonass:
      switch (sig_id) {
        case 0: return code('1', 'C');  // L1 OF
        case 2: return code('2', 'C');  // L2 OF
        default: return SignalCode{};
      }
    case GnssSystem::kNavic: return sig_id == 0 ? code('5', 'A') : SignalCode{};  // L5 A (SPS)
    case GnssSystem::kNone: break;
  }
  return SignalCode{};
}

}  // namespace skyray::hal
