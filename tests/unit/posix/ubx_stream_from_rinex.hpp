// A recorded-receiver UBX stream made from the bundled GEONET RINEX (station
// 0759, RTKLIB test data, BSD-2): every observation epoch becomes an RXM-RAWX
// frame (GPS L1 C/A), and each broadcast ephemeris becomes the three LNAV
// subframes a receiver would send as RXM-SFRBX, released at the first epoch
// at or after its transmission time (RINEX "transmission time of message"),
// like a receiver that decodes the navigation message as it arrives. The
// Klobuchar page (subframe 4 page 18) follows the first epoch.
// The encoders are hal/ubx's; their round trip is tested in tests/unit/hal_ubx.
#pragma once
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/time/gnss_time.hpp"
#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/rxm_rawx.hpp"
#include "hal/ubx/rxm_sfrbx.hpp"
#include "hal/ubx/ubx_writer.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"

namespace skyray::test {

struct UbxStream {
  std::vector<std::uint8_t> bytes;
  int epochs = 0;
  int ephemerides = 0;
  double approx_pos_ecef_m[3] = {0, 0, 0};  ///< RINEX header APPROX POSITION XYZ (GEONET: cm-accurate)
  std::string error;
};

inline void append_frame(std::vector<std::uint8_t>* out, std::uint8_t cls, std::uint8_t id, const std::uint8_t* payload,
                         std::size_t n) {
  std::vector<std::uint8_t> frame(n + 8);
  const auto r = hal::write_ubx_frame(cls, id, payload, n, frame.data(), frame.size());
  if (r.ok()) out->insert(out->end(), frame.begin(), frame.begin() + static_cast<long>(r.value()));
}

inline void append_lnav(std::vector<std::uint8_t>* out, int prn, const hal::LnavSubframe& sf) {
  hal::SfrbxMessage m;
  m.gnss_id = 0;
  m.sv_id = static_cast<std::uint8_t>(prn);
  m.num_words = 10;
  m.version = 2;
  hal::lnav_unpack_words(sf, m.words);
  std::uint8_t payload[8 + 4 * hal::kMaxSfrbxWords];
  const auto n = hal::encode_rxm_sfrbx(m, payload, sizeof payload);
  if (n.ok()) append_frame(out, 0x02, 0x13, payload, n.value());
}

inline UbxStream ubx_stream_from_rinex(const std::string& obs_path, const std::string& nav_path) {
  UbxStream s;
  ports::ParseError err;
  ports::NavData nav;
  if (!ports::read_rinex_nav(nav_path, &nav, &err)) {
    s.error = err.to_string();
    return s;
  }
  nav.finalize();
  std::vector<KeplerEphemeris> eph;
  for (const auto& e : nav.eph)
    if (e.sat.sys == GnssSystem::kGps) eph.push_back(e);
  std::stable_sort(eph.begin(), eph.end(),
                   [](const KeplerEphemeris& a, const KeplerEphemeris& b) { return diff_s(a.ttr, b.ttr) < 0.0; });
  std::vector<bool> sent(eph.size(), false);
  ports::RinexObsReader reader;
  if (!reader.open(obs_path, &err)) {
    s.error = err.to_string();
    return s;
  }
  for (int k = 0; k < 3; ++k) s.approx_pos_ecef_m[k] = reader.header().approx_pos_ecef_m[k];
  auto epoch = std::make_unique<ObsEpoch>();
  auto rawx = std::make_unique<hal::RawxMessage>();
  std::vector<std::uint8_t> payload(hal::kRawxHeaderBytes + hal::kRawxMeasBytes * hal::kMaxRawxMeas);
  while (reader.next(epoch.get(), &err)) {
    int week = 0;
    double tow = 0.0;
    epoch->time.to_week_tow(&week, &tow);
    *rawx = hal::RawxMessage{};
    rawx->rcv_tow_s = tow;
    rawx->week = static_cast<std::uint16_t>(week);
    rawx->leap_s = static_cast<std::int8_t>(leap_seconds_at_gpst(epoch->time));
    rawx->rec_stat = hal::rawx_rec::kLeapSec;
    rawx->version = 1;
    int n = 0;
    for (int i = 0; i < epoch->n && n < hal::kMaxRawxMeas; ++i) {
      const SatObs& so = epoch->sats[i];
      if (so.sat.sys != GnssSystem::kGps) continue;
      const SignalObs& l1 = so.sig[0];
      if (l1.pr_m == 0.0 || l1.code.band != '1') continue;
      hal::RawxMeas& m = rawx->meas[n++];
      m.pr_m = l1.pr_m;
      m.cp_cyc = l1.cp_cyc;
      m.dop_hz = static_cast<float>(l1.dop_hz);
      m.gnss_id = 0;
      m.sv_id = so.sat.prn;
      m.sig_id = 0;  // L1 C/A
      m.locktime_ms = 64500;
      m.cno_dbhz = static_cast<std::uint8_t>(l1.cn0_dbhz > 0 ? l1.cn0_dbhz : 45);
      m.pr_stdev = 5;
      m.cp_stdev = 2;
      m.do_stdev = 5;
      m.trk_stat = static_cast<std::uint8_t>(hal::rawx_trk::kPrValid |
                                             (l1.cp_cyc != 0.0 ? (hal::rawx_trk::kCpValid | hal::rawx_trk::kHalfCyc) : 0));
    }
    rawx->num_meas = static_cast<std::uint8_t>(n);
    const auto len = hal::encode_rxm_rawx(*rawx, payload.data(), payload.size());
    if (!len.ok()) {
      s.error = "RAWX encode failed";
      return s;
    }
    append_frame(&s.bytes, 0x02, 0x15, payload.data(), len.value());
    for (std::size_t k = 0; k < eph.size(); ++k) {
      if (sent[k] || diff_s(eph[k].ttr, epoch->time) > 0.0) continue;
      hal::LnavSubframe sf[3];
      hal::lnav_encode_ephemeris(eph[k], &sf[0], &sf[1], &sf[2]);
      for (const auto& f : sf) append_lnav(&s.bytes, eph[k].sat.prn, f);
      sent[k] = true;
      ++s.ephemerides;
    }
    if (s.epochs == 0) {
      hal::LnavSubframe sf4;
      hal::lnav_encode_klobuchar(nav.ion_gps, tow, &sf4);
      append_lnav(&s.bytes, 1, sf4);
    }
    ++s.epochs;
  }
  if (err.set) s.error = err.to_string();
  return s;
}

}  // namespace skyray::test
