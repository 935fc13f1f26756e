// Byte stream in, decoded UBX messages out: framer + RAWX (and its ObsEpoch)
// + SFRBX ephemeris assembly + NAV-PVT, all in one fixed-size object.
// Other message classes are counted and passed on as raw frames.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/gnss/observation.hpp"
#include "hal/ubx/ephemeris_assembler.hpp"
#include "hal/ubx/nav_pvt.hpp"
#include "hal/ubx/rawx_to_obs.hpp"
#include "hal/ubx/rxm_rawx.hpp"
#include "hal/ubx/rxm_sfrbx.hpp"
#include "hal/ubx/ubx_framer.hpp"

namespace skyray::hal {

/// Receives what UbxDecoder produces; the references are valid only during the call.
class UbxMessageSink {
 public:
  virtual void on_frame(const UbxFrame&) {}
  virtual void on_rawx(const RawxMessage&) {}
  virtual void on_obs_epoch(const ObsEpoch&) {}
  virtual void on_sfrbx(const SfrbxMessage&) {}
  virtual void on_ephemeris(const KeplerEphemeris&) {}
  virtual void on_klobuchar(const KlobucharParams&) {}      ///< GPS (LNAV SF4 page 18)
  virtual void on_klobuchar_bds(const KlobucharParams&) {}  ///< BeiDou (D1 SF1)
  virtual void on_nav_pvt(const NavPvt&) {}

 protected:
  ~UbxMessageSink() = default;
};

struct UbxDecoderStats {
  std::uint32_t rawx = 0, sfrbx = 0, nav_pvt = 0, other = 0;
  std::uint32_t decode_errors = 0;  ///< frames that passed the checksum but not the message decoder
  Status last_error = Status::kOk;
};

// Not polymorphic itself (the frame callback goes through a member adapter), so
// code built with RTTI and UBSan's vptr check can use it although hal/ has no RTTI.
class UbxDecoder {
 public:
  explicit UbxDecoder(UbxMessageSink* sink = nullptr);  // out of line: see the class comment
  UbxDecoder(const UbxDecoder&) = delete;
  UbxDecoder& operator=(const UbxDecoder&) = delete;

  void feed(const std::uint8_t* data, std::size_t n) { framer_.feed(data, n); }
  /// End of a replayed file: see UbxFramerBase::flush().
  void flush() { framer_.flush(); }
  void set_sink(UbxMessageSink* sink) { sink_ = sink; }
  const UbxFramerStats& framer_stats() const { return framer_.stats(); }
  const UbxDecoderStats& stats() const { return stats_; }
  const AssemblerStats& assembler_stats() const { return assembler_.stats(); }
  const RawxConvertStats& convert_stats() const { return converter_.stats(); }
  const RawxObsConverter& converter() const { return converter_; }
  EphemerisAssembler& assembler() { return assembler_; }

 private:
  struct FrameAdapter final : UbxFrameHandler {
    explicit FrameAdapter(UbxDecoder* d);
    void on_ubx_frame(const UbxFrame& frame) override;
    UbxDecoder* self;
  };
  void on_frame(const UbxFrame& frame);
  void error(Status s) {
    ++stats_.decode_errors;
    stats_.last_error = s;
  }

  FrameAdapter adapter_;
  UbxFramer<> framer_;
  UbxMessageSink* sink_;
  RawxMessage rawx_;
  ObsEpoch epoch_;
  RawxObsConverter converter_;
  SfrbxMessage sfrbx_;
  EphemerisAssembler assembler_;
  AssemblerOutput assembled_;
  NavPvt pvt_;
  UbxDecoderStats stats_;
};

}  // namespace skyray::hal
