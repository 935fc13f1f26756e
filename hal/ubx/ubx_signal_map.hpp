// u-blox gnssId/svId/sigId -> skyray satellite and RINEX 3 signal code.
// The code table follows RTKLIB's UBX decoder (src/rcv/ublox.c ubx_sig, b34),
// because our reference observations are written by RTKLIB convbin; the full
// table is in docs/hal-ubx.md. Signals RTKLIB has no code for map to none.
#pragma once
#include <cstdint>

#include "core/gnss/observation.hpp"
#include "core/gnss/sat_id.hpp"

namespace skyray::hal {

/// gnssId -> system; IMES (4) and unknown ids give kNone.
GnssSystem ubx_system(std::uint8_t gnss_id);
/// Satellite from gnssId/svId. QZSS svId 1..10 is PRN 193..202 (SatId keeps PRN-192);
/// GLONASS svId 255 (slot unknown) and out-of-range ids give an invalid SatId.
SatId ubx_satellite(std::uint8_t gnss_id, std::uint8_t sv_id);
/// Signal code from gnssId and sigId. `rawx_version` 0 (M8: sigId reserved)
/// gives RTKLIB's default: BDS "2I", GAL "1X", others "1C".
SignalCode ubx_signal_code(std::uint8_t gnss_id, std::uint8_t sig_id, std::uint8_t rawx_version);

}  // namespace skyray::hal
