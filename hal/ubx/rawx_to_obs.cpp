#include "hal/ubx/rawx_to_obs.hpp"

#include "core/gnss/signals.hpp"
#include "hal/ubx/ubx_signal_map.hpp"

namespace skyray::hal {
namespace {

constexpr std::uint8_t kLliSlip = 0x01;
constexpr std::uint8_t kLliHalfCycle = 0x02;

bool is_beidou_geo(const SatId& s) { return s.sys == GnssSystem::kBeidou && (s.prn <= 5 || s.prn >= 59); }

}  // namespace

void RawxObsConverter::reset() {
  for (auto& sat : lock_)
    for (auto& slot : sat) slot = LockState{};
  for (auto& k : glo_fcn_) k = static_cast<std::int8_t>(kUnknownGlonassFcn);
  stats_ = RawxConvertStats{};
}

int RawxObsConverter::glonass_fcn(int slot) const {
  if (slot < 1 || slot > kMaxSatGlo) return kUnknownGlonassFcn;
  return glo_fcn_[slot - 1];
}

Status RawxObsConverter::convert(const RawxMessage& msg, ObsEpoch* out) {
  if (out == nullptr) return Status::kInvalidArgument;
  out->n = 0;
  out->flag = 0;
  if (msg.week == 0) return Status::kInvalidArgument;
  out->time = GnssTime::from_week_tow(msg.week, msg.rcv_tow_s);
  const bool clock_reset = (msg.rec_stat & rawx_rec::kClkReset) != 0;
  Status status = Status::kOk;

  for (int i = 0; i < msg.num_meas; ++i) {
    const RawxMeas& m = msg.meas[i];
    const SatId sat = ubx_satellite(m.gnss_id, m.sv_id);
    if (!sat.valid()) {
      ++stats_.unknown_satellite;
      continue;
    }
    // freqId is the GLONASS channel + 7 (0..13); other values are not a channel.
    if (sat.sys == GnssSystem::kGlonass && m.freq_id <= 13) {
      glo_fcn_[sat.prn - 1] = static_cast<std::int8_t>(m.freq_id - 7);
    }
    const SignalCode code = ubx_signal_code(m.gnss_id, m.sig_id, msg.version);
    const int slot = code.empty() ? -1 : frequency_slot(sat.sys, code.band);
    if (slot < 0) {
      ++stats_.unknown_signal;
      continue;
    }
    SatObs* so = nullptr;
    for (int k = 0; k < out->n; ++k) {
      if (out->sats[k].sat == sat) so = &out->sats[k];
    }
    if (so == nullptr) {
      if (out->n >= kMaxObsPerEpoch) {
        ++stats_.dropped_capacity;
        status = Status::kCapacityExceeded;
        continue;
      }
      so = &out->sats[out->n++];
      *so = SatObs{};
      so->sat = sat;
    }

    // Loss-of-lock state is tracked per satellite and slot, whichever code wins it.
    LockState& ls = lock_[sat.index()][slot];
    const std::uint8_t sub_half = (m.trk_stat & rawx_trk::kSubHalfCyc) ? 1 : 0;
    const bool slip = m.locktime_ms == 0 || m.locktime_ms < ls.locktime_ms || sub_half != ls.sub_half_cyc ||
                      clock_reset;
    ls.locktime_ms = m.locktime_ms;
    ls.sub_half_cyc = sub_half;

    SignalObs& dst = so->sig[slot];
    if (!dst.code.empty() && code_priority(sat.sys, dst.code) >= code_priority(sat.sys, code)) continue;

    SignalObs s;
    s.code = code;
    s.pr_m = (m.trk_stat & rawx_trk::kPrValid) ? m.pr_m : 0.0;
    const bool cp_ok = (m.trk_stat & rawx_trk::kCpValid) && m.cp_cyc != -0.5 &&
                       (m.cp_stdev & 0x0Fu) <= kRawxCpStdevValidMax;
    s.cp_cyc = cp_ok ? m.cp_cyc : 0.0;
    if (s.cp_cyc != 0.0 && is_beidou_geo(sat)) s.cp_cyc += 0.5;
    s.dop_hz = static_cast<double>(m.dop_hz);
    s.cn0_dbhz = static_cast<double>(m.cno_dbhz);
    s.lli = static_cast<std::uint8_t>((slip ? kLliSlip : 0) |
                                      ((m.trk_stat & rawx_trk::kHalfCyc) ? 0 : kLliHalfCycle));
    dst = s;
  }
  return status;
}

}  // namespace skyray::hal
