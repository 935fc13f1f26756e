#include "ports/tools/ubx_stream_writer.hpp"

#include <cmath>

#include "hal/ubx/bds_dnav.hpp"
#include "hal/ubx/gal_inav.hpp"
#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/rxm_rawx.hpp"
#include "hal/ubx/rxm_sfrbx.hpp"
#include "hal/ubx/ubx_frame.hpp"
#include "hal/ubx/ubx_signal_map.hpp"
#include "hal/ubx/ubx_writer.hpp"

namespace skyray::tools {
namespace {

// u-blox gnssId (interface description, "GNSS identifiers").
int ubx_gnss_id(GnssSystem sys) {
  switch (sys) {
    case GnssSystem::kGps: return 0;
    case GnssSystem::kSbas: return 1;
    case GnssSystem::kGalileo: return 2;
    case GnssSystem::kBeidou: return 3;
    case GnssSystem::kQzss: return 5;
    case GnssSystem::kGlonass: return 6;
    case GnssSystem::kNavic: return 7;
    default: return -1;
  }
}

/// Inverse of hal ubx_signal_code() for RAWX version 1, by search over sigId.
int ubx_sig_id(int gnss_id, const SignalCode& code) {
  for (int sig = 0; sig < 16; ++sig) {
    const SignalCode c = hal::ubx_signal_code(static_cast<std::uint8_t>(gnss_id), static_cast<std::uint8_t>(sig), 1);
    if (c.band == code.band && c.attr == code.attr) return sig;
  }
  return -1;
}

}  // namespace

void UbxStreamWriter::frame(std::uint8_t cls, std::uint8_t id, const std::uint8_t* payload, std::size_t len) {
  std::vector<std::uint8_t> buf(len + 8);
  const auto n = hal::write_ubx_frame(cls, id, payload, len, buf.data(), buf.size());
  if (!n.ok()) return;
  out_.insert(out_.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n.value()));
  ++frames_;
}

void UbxStreamWriter::sfrbx(std::uint8_t gnss_id, std::uint8_t sv_id, std::uint8_t sig_id, const std::uint32_t* words,
                            int n) {
  hal::SfrbxMessage m;
  m.gnss_id = gnss_id;
  m.sv_id = sv_id;
  m.sig_id = sig_id;
  m.num_words = static_cast<std::uint8_t>(n);
  m.version = 2;
  for (int i = 0; i < n; ++i) m.words[i] = words[i];
  std::uint8_t payload[hal::kSfrbxHeaderBytes + 4 * hal::kMaxSfrbxWords];
  const auto len = hal::encode_rxm_sfrbx(m, payload, sizeof payload);
  if (len.ok()) frame(hal::ubx_msg::kClassRxm, hal::ubx_msg::kIdRxmSfrbx, payload, len.value());
}

Status UbxStreamWriter::add_ephemeris(const KeplerEphemeris& eph) {
  std::uint32_t words[hal::kLnavWords];
  const auto sv = eph.sat.prn;
  switch (eph.sat.sys) {
    case GnssSystem::kGps:
    case GnssSystem::kQzss: {
      hal::LnavSubframe sf[3];
      hal::lnav_encode_ephemeris(eph, &sf[0], &sf[1], &sf[2]);
      const auto gid = static_cast<std::uint8_t>(ubx_gnss_id(eph.sat.sys));
      for (const auto& s : sf) {
        hal::lnav_unpack_words(s, words);
        sfrbx(gid, sv, 0, words, hal::kLnavWords);
      }
      return Status::kOk;
    }
    case GnssSystem::kBeidou:
      if (hal::bds_is_geo(sv)) {
        hal::BdsSubframe pages[hal::kBdsD2Pages];
        hal::bds_encode_d2(eph, pages);
        for (const auto& p : pages) {
          hal::bds_unpack_words(p, words);
          sfrbx(3, sv, 1, words, 10);
        }
      } else {
        hal::BdsSubframe sf[3];
        hal::bds_encode_d1(eph, sf);
        for (const auto& s : sf) {
          hal::bds_unpack_words(s, words);
          sfrbx(3, sv, 0, words, 10);
        }
      }
      return Status::kOk;
    case GnssSystem::kGalileo: {
      if ((eph.code & 0x5) == 0) return Status::kUnsupported;  // F/NAV record: no I/NAV encoder for it
      hal::InavWord w[5];
      hal::inav_encode_ephemeris(eph, w);
      // Nominal E1-B order puts word type 5 after 2, 4, 1, 3 (Galileo OS SIS ICD Table 41).
      for (int k : {1, 3, 0, 2, 4}) {
        std::uint32_t page[hal::kInavPageWords];
        hal::inav_word_to_page(w[k], page);
        sfrbx(2, sv, 1, page, static_cast<int>(hal::kInavPageWords));
      }
      return Status::kOk;
    }
    default:
      return Status::kUnsupported;
  }
}

void UbxStreamWriter::add_gps_klobuchar(const KlobucharParams& ion, int prn, double how_tow_s) {
  hal::LnavSubframe sf4;
  hal::lnav_encode_klobuchar(ion, how_tow_s, &sf4);
  std::uint32_t words[hal::kLnavWords];
  hal::lnav_unpack_words(sf4, words);
  sfrbx(0, static_cast<std::uint8_t>(prn), 0, words, hal::kLnavWords);
}

int UbxStreamWriter::add_rawx(const ObsEpoch& epoch, int leap_s) {
  static hal::RawxMessage msg;  // 8 KiB of blocks: not on the stack
  msg = hal::RawxMessage{};
  int week = 0;
  double tow = 0.0;
  epoch.time.to_week_tow(&week, &tow);
  msg.rcv_tow_s = tow;
  msg.week = static_cast<std::uint16_t>(week);
  msg.version = 1;
  if (leap_s >= 0) {
    msg.leap_s = static_cast<std::int8_t>(leap_s);
    msg.rec_stat = hal::rawx_rec::kLeapSec;
  }
  const double t_s = epoch.time.to_seconds();
  int n = 0;
  for (int i = 0; i < epoch.n; ++i) {
    const SatObs& so = epoch.sats[i];
    const int gid = ubx_gnss_id(so.sat.sys);
    if (gid < 0 || gid == 6) continue;  // GLONASS: no ephemeris encoder, so no use for its RAWX here
    for (int f = 0; f < kNumFreqSlots && n < hal::kMaxRawxMeas; ++f) {
      const SignalObs& s = so.sig[f];
      if (s.pr_m == 0.0 && s.cp_cyc == 0.0) continue;
      const int sig = ubx_sig_id(gid, s.code);
      if (sig < 0) continue;  // e.g. GPS L1 P(Y), L2 P(Y): a u-blox receiver has no such signal
      hal::RawxMeas& m = msg.meas[n++];
      m.gnss_id = static_cast<std::uint8_t>(gid);
      m.sv_id = so.sat.prn;  // QZSS: SatId keeps PRN-192, which is the u-blox svId
      m.sig_id = static_cast<std::uint8_t>(sig);
      m.pr_m = s.pr_m;
      m.cp_cyc = s.cp_cyc;
      m.dop_hz = static_cast<float>(s.dop_hz);
      m.cno_dbhz = static_cast<std::uint8_t>(std::lround(std::fmin(std::fmax(s.cn0_dbhz, 0.0), 255.0)));
      m.pr_stdev = 5;  // 0.32 m: not used by the RTKLIB error model
      m.cp_stdev = 1;  // 0.004 cycles, below RTKLIB's validity limit 5
      m.do_stdev = 5;
      if (s.pr_m != 0.0) m.trk_stat |= hal::rawx_trk::kPrValid;
      Lock& lock = lock_[static_cast<std::size_t>(so.sat.index() * kNumFreqSlots + f)];
      if (s.cp_cyc != 0.0) {
        m.trk_stat |= hal::rawx_trk::kCpValid;
        if ((s.lli & 2) == 0) m.trk_stat |= hal::rawx_trk::kHalfCyc;
        // A slip (LLI bit 0) restarts the lock time, as the receiver's locktime does.
        if (lock.since_s < 0.0 || (s.lli & 1) != 0) lock.since_s = t_s;
        const double ms = (t_s - lock.since_s) * 1000.0;
        m.locktime_ms = static_cast<std::uint16_t>(std::fmin(ms, 64500.0));
      } else {
        lock.since_s = -1.0;
      }
    }
  }
  msg.num_meas = static_cast<std::uint8_t>(n);
  static std::uint8_t payload[hal::kRawxHeaderBytes + hal::kRawxMeasBytes * hal::kMaxRawxMeas];
  const auto len = hal::encode_rxm_rawx(msg, payload, sizeof payload);
  if (len.ok()) frame(hal::ubx_msg::kClassRxm, hal::ubx_msg::kIdRxmRawx, payload, len.value());
  return n;
}

}  // namespace skyray::tools
