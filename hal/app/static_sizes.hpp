// sizeof() of every static structure of the ECU GNSS path, as one table that
// the host tool ports/tools/memory_layout and the firmware (`skyray_fw --sizes`,
// i.e. Cortex-M7 sizes) both print; tests/tools/memory_report.sh puts both
// into docs/embedded.md.
#pragma once
#include <array>
#include <cstddef>

#include "core/map/configured_map_storage.hpp"
#include "hal/app/byte_ring.hpp"
#include "hal/app/lidar_aided_runner.hpp"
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

/// The LiDAR-aided path of the build's configuration (skyray/config.hpp);
/// RevolutionPoints is the Velodyne sweep buffer of the runner.
template <std::size_t RevolutionPoints>
constexpr std::array<StaticSize, 17> pipeline_static_sizes() {
  using Map = ConfiguredMapStorage;
  return {{
      {"LidarAidedRunner (decoders + engine + frame buffers)", sizeof(LidarAidedRunner<RevolutionPoints>), true},
      {"  LidarAidedEngine (ephemerides + histories + pipeline + epoch)", sizeof(LidarAidedEngine), false},
      {"    NlosPipeline (map object + 4 solvers)", sizeof(NlosPipeline), false},
      {"    EpochOutput", sizeof(EpochOutput), false},
      {"    PoseHistory<kAttitudeSamples>", sizeof(PoseHistory<config::kAttitudeSamples>), false},
      {"    PoseHistory<kOdometrySamples>", sizeof(PoseHistory<config::kOdometrySamples>), false},
      {"  VelodyneFrameSource<kRevolutionPoints> (2 sweep buffers)", sizeof(VelodyneFrameSource<RevolutionPoints>), false},
      {"  LidarPoint frame buffer (kRevolutionPoints)", sizeof(LidarPoint) * RevolutionPoints, false},
      {"  UbxDecoder", sizeof(UbxDecoder), false},
      {"  XsensAttitudeSource", sizeof(XsensAttitudeSource), false},
      {"ConfiguredMapStorage (sliding-window map)", sizeof(Map), true},
      {"  frames + voxel records (N_sw x voxels per frame)", sizeof(Map::frames) + sizeof(Map::voxels), false},
      {"  hash grid slots", sizeof(Map::slots), false},
      {"  brick torus (kBrickCells counters)", sizeof(Map::bricks), false},
      {"  brick slots", sizeof(Map::brick_slots), false},
      {"  per-frame grouping (index, entries)", sizeof(Map::group_index) + sizeof(Map::group_entries), false},
      {"Receive rings (UBX + LiDAR + Xsens + odometry)",
       sizeof(ByteRing<config::kUbxRingBytes>) + sizeof(ByteRing<config::kLidarRingBytes>) +
           sizeof(ByteRing<config::kXsensRingBytes>) + sizeof(ByteRing<config::kOdometryRingBytes>),
       true},
  }};
}

}  // namespace skyray::hal
