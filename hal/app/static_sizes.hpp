// sizeof() of every static structure of the ECU GNSS path, as one table that
// the host tool ports/tools/memory_layout and the firmware (`skyray_fw --sizes`,
// i.e. Cortex-M7 sizes) both print; tests/tools/memory_report.sh puts both
// into docs/embedded.md.
#pragma once
#include <cstddef>

#include "hal/app/byte_ring.hpp"
#include "hal/app/ubx_position_engine.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "skyray/config.hpp"

namespace skyray::hal {

/// UART receive ring of the firmware (about 0.5 s of RAWX + SFRBX at 115 200 Bd;
/// size from skyray/config.hpp).
using FirmwareUartRing = ByteRing<config::kUbxRingBytes>;

struct StaticSize {
  const char* name;
  std::size_t bytes;
  bool in_arena;  ///< an object the firmware places in its static arena (the rest are members)
};

inline constexpr StaticSize kStaticSizes[] = {
    {"UbxDecoder (framer + RAWX + SFRBX assembler + NAV-PVT)", sizeof(UbxDecoder), true},
    {"UbxPositionEngine (table + solver + solution + epoch copy)", sizeof(UbxPositionEngine), true},
    {"FirmwareUartRing (ByteRing<kUbxRingBytes>)", sizeof(FirmwareUartRing), true},
    {"  EngineEphemerisTable", sizeof(EngineEphemerisTable), false},
    {"  KeplerEphemeris (one record)", sizeof(KeplerEphemeris), false},
    {"  SppSolver", sizeof(SppSolver), false},
    {"  SppSolution", sizeof(SppSolution), false},
    {"  ObsEpoch", sizeof(ObsEpoch), false},
    {"  UbxFramer<>", sizeof(UbxFramer<>), false},
    {"  RawxMessage", sizeof(RawxMessage), false},
    {"  RawxObsConverter", sizeof(RawxObsConverter), false},
    {"  EphemerisAssembler", sizeof(EphemerisAssembler), false},
};

inline constexpr std::size_t kEcuGnssArenaBytes =
    sizeof(UbxDecoder) + sizeof(UbxPositionEngine) + sizeof(FirmwareUartRing);

}  // namespace skyray::hal
