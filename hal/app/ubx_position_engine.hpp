// The ECU's GNSS position path, shared byte for byte by the Cortex-M7 firmware
// (ports/baremetal) and the host replay (ports/tools/ubx_replay): it listens to
// UbxDecoder, keeps the decoded broadcast ephemerides in a fixed table and the
// latest Klobuchar coefficients, and on every RXM-RAWX epoch runs SppSolver
// (RTKLIB weighting and validation gate unless configured otherwise) and hands
// the solution to a PositionOutput. No heap, no exceptions; all state is in
// the object (place it in static storage, it is tens of KiB).
#pragma once
#include <cstdint>

#include "core/solver/spp_solver.hpp"
#include "hal/app/ephemeris_table.hpp"
#include "hal/ubx/ubx_decoder.hpp"

#include "skyray/config.hpp"

namespace skyray::hal {

/// Build-time capacity (skyray/config.hpp): Keplerian ephemerides kept (about two
/// uploads per satellite of GPS + Galileo + BeiDou; the oldest toe is evicted beyond it).
constexpr int kEngineEphemerisCapacity = config::kEphemerisCapacity;
using EngineEphemerisTable = EphemerisTable<kEngineEphemerisCapacity>;

struct PositionEngineConfig {
  SppOptions spp;  ///< defaults: GPS only, RTKLIB weighting and gate, 15 deg mask
};

/// RINEX system letters ("G,C,E"; commas optional) to a mask, for the firmware's
/// and the replay's --systems option. kInvalidArgument on an unknown letter or none.
Status parse_system_letters(const char* letters, SystemMask* mask);

/// One epoch's outcome; `solution` is valid only during the call.
struct PositionReport {
  GnssTime epoch_time;  ///< receiver time of the RAWX epoch (GPST)
  Status status = Status::kNotFound;
  const SppSolution* solution = nullptr;
  int n_obs = 0;  ///< satellites of the selected systems in the epoch
};

/// Where solutions go (firmware: semihosting printf; host: stdout or a test).
class PositionOutput {
 public:
  virtual void on_position(const PositionReport& report) = 0;

 protected:
  ~PositionOutput() = default;
};

struct PositionEngineStats {
  std::uint32_t epochs = 0, solved = 0;  ///< solved = status kOk
  std::uint32_t ephemerides = 0, klobuchar = 0;
};

// Not polymorphic itself (the decoder talks to a member adapter, as in
// UbxDecoder), so host code built with RTTI and UBSan's vptr check can hold it.
class UbxPositionEngine {
 public:
  explicit UbxPositionEngine(const PositionEngineConfig& config, PositionOutput* output = nullptr);
  UbxPositionEngine(const UbxPositionEngine&) = delete;
  UbxPositionEngine& operator=(const UbxPositionEngine&) = delete;

  /// Give this to UbxDecoder (constructor or set_sink()).
  UbxMessageSink* sink() { return &adapter_; }
  void set_output(PositionOutput* output) { output_ = output; }

  void add_ephemeris(const KeplerEphemeris& eph);
  void set_klobuchar(const KlobucharParams& ion) { ion_gps_ = ion; }
  void set_klobuchar_bds(const KlobucharParams& ion) { ion_bds_ = ion; }
  /// Run SPP on one epoch (systems outside the configuration are dropped first,
  /// as RTKLIB procpos does) and report it. Returns the solution status.
  Status process_epoch(const ObsEpoch& epoch);

  NavView nav_view() const;
  const EngineEphemerisTable& ephemerides() const { return table_; }
  const SppSolution& last_solution() const { return solution_; }
  const PositionEngineStats& stats() const { return stats_; }
  const PositionEngineConfig& config() const { return config_; }

 private:
  struct SinkAdapter final : UbxMessageSink {
    explicit SinkAdapter(UbxPositionEngine* e);
    void on_obs_epoch(const ObsEpoch& epoch) override;
    void on_ephemeris(const KeplerEphemeris& eph) override;
    void on_klobuchar(const KlobucharParams& ion) override;
    void on_klobuchar_bds(const KlobucharParams& ion) override;
    UbxPositionEngine* self;
  };

  PositionEngineConfig config_;
  SinkAdapter adapter_;
  PositionOutput* output_;
  SppSolver solver_;
  EngineEphemerisTable table_;
  KlobucharParams ion_gps_, ion_bds_;
  ObsEpoch selected_;  // the epoch restricted to the configured systems
  SppSolution solution_;
  PositionEngineStats stats_;
};

}  // namespace skyray::hal
