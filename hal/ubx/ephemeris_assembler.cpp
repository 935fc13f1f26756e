#include "hal/ubx/ephemeris_assembler.hpp"

#include "hal/ubx/ubx_signal_map.hpp"

namespace skyray::hal {
namespace {
// SFRBX sigId values (meaningful from version 2 on): docs/protocols.md 1.2 table.
constexpr std::uint8_t kSigGpsL1ca = 0, kSigGalE1b = 1, kSigBdsB1iD1 = 0, kSigBdsB1iD2 = 1;

int geo_slot(int prn) { return prn <= 5 ? prn - 1 : prn - 59 + 5; }
}  // namespace

void EphemerisAssembler::reset() {
  for (auto& s : gps_) s = LnavState{};
  for (auto& s : qzs_) s = LnavState{};
  for (auto& s : bds_d1_) s = BdsD1State{};
  for (auto& s : bds_d2_) s = BdsD2State{};
  for (auto& s : gal_) s = InavState{};
  stats_ = AssemblerStats{};
}

Status EphemerisAssembler::report(const KeplerEphemeris& eph, Issue* last, AssemblerOutput* out) {
  const std::int64_t toc_s = eph.toc.sec;
  if (last->iode == eph.iode && last->iodc == eph.iodc && last->toes == eph.toes && last->toc_s == toc_s) {
    return Status::kOk;  // the same upload again
  }
  last->iode = eph.iode;
  last->iodc = eph.iodc;
  last->toes = eph.toes;
  last->toc_s = toc_s;
  out->has_ephemeris = true;
  out->eph = eph;
  ++stats_.ephemerides;
  return Status::kOk;
}

Status EphemerisAssembler::add(const SfrbxMessage& msg, AssemblerOutput* out) {
  if (out == nullptr) return Status::kInvalidArgument;
  *out = AssemblerOutput{};
  const SatId sat = ubx_satellite(msg.gnss_id, msg.sv_id);
  if (!sat.valid()) {
    ++stats_.ignored;
    return Status::kUnsupported;
  }
  switch (sat.sys) {
    case GnssSystem::kGps:
      return add_lnav(msg, sat, &gps_[sat.prn - 1], out);
    case GnssSystem::kQzss:
      return add_lnav(msg, sat, &qzs_[sat.prn - 1], out);
    case GnssSystem::kBeidou:
      return add_bds(msg, sat, out);
    case GnssSystem::kGalileo:
      return add_inav(msg, sat, out);
    default:
      ++stats_.ignored;
      return Status::kUnsupported;
  }
}

Status EphemerisAssembler::add_lnav(const SfrbxMessage& msg, SatId sat, LnavState* st, AssemblerOutput* out) {
  // From version 2 on sigId tells L1 C/A LNAV from L2C/L5 CNAV (docs/protocols.md 1.3).
  if ((msg.version >= 2 && msg.sig_id != kSigGpsL1ca) || msg.num_words < kLnavWords) {
    ++stats_.ignored;
    return Status::kUnsupported;
  }
  const LnavSubframe sf = lnav_pack_words(msg.words);
  const int id = lnav_subframe_id(sf);
  if (id < 1 || id > 5) {
    ++stats_.bad_frames;
    return Status::kMalformed;
  }
  ++stats_.subframes;
  if (id == 4) {
    if (sat.sys == GnssSystem::kGps && lnav_decode_klobuchar(sf, &out->ion_gps) == Status::kOk) {
      out->has_klobuchar = true;
    }
    return Status::kOk;
  }
  if (id == 5) return Status::kOk;  // almanac pages are not kept
  st->sf[id - 1] = sf;
  st->have = static_cast<std::uint8_t>(st->have | (1u << (id - 1)));
  if (id != 3 || st->have != 0x7) return Status::kOk;
  KeplerEphemeris eph;
  const Status s = lnav_decode_ephemeris(st->sf[0], st->sf[1], st->sf[2], sat, ref_week_, &eph);
  if (s != Status::kOk) {
    ++stats_.inconsistent;
    return s;
  }
  return report(eph, &st->last, out);
}

Status EphemerisAssembler::add_bds(const SfrbxMessage& msg, SatId sat, AssemblerOutput* out) {
  const bool geo = bds_is_geo(sat.prn);
  if ((msg.version >= 2 && msg.sig_id != (geo ? kSigBdsB1iD2 : kSigBdsB1iD1)) || msg.num_words < kBdsWords) {
    ++stats_.ignored;
    return Status::kUnsupported;
  }
  const BdsSubframe sf = bds_pack_words(msg.words);
  const int id = bds_subframe_id(sf);
  if (id < 1 || id > 5) {
    ++stats_.bad_frames;
    return Status::kMalformed;
  }
  ++stats_.subframes;
  KeplerEphemeris eph;
  if (geo) {
    if (id != 1) return Status::kOk;  // D2 ephemeris is all in subframe 1
    const int page = bds_d2_page(sf);
    if (page < 1 || page > kBdsD2Pages) {
      ++stats_.bad_frames;
      return Status::kMalformed;
    }
    BdsD2State& st = bds_d2_[geo_slot(sat.prn)];
    st.page[page - 1] = sf;
    st.have = static_cast<std::uint16_t>(st.have | (1u << (page - 1)));
    constexpr std::uint16_t kNeeded = 0x3FD;  // pages 1 and 3..10
    if (page != kBdsD2Pages || (st.have & kNeeded) != kNeeded) return Status::kOk;
    const Status s = bds_decode_d2(st.page, sat, &eph);
    if (s != Status::kOk) {
      ++stats_.inconsistent;
      return s;
    }
    return report(eph, &st.last, out);
  }
  if (id > 3) return Status::kOk;  // almanac subframes
  if (id == 1 && bds_decode_d1_klobuchar(sf, &out->ion_bds) == Status::kOk) out->has_klobuchar_bds = true;
  BdsD1State& st = bds_d1_[sat.prn - 1];
  st.sf[id - 1] = sf;
  st.have = static_cast<std::uint8_t>(st.have | (1u << (id - 1)));
  if (id != 3 || st.have != 0x7) return Status::kOk;
  const Status s = bds_decode_d1(st.sf, sat, &eph);
  if (s != Status::kOk) {
    ++stats_.inconsistent;
    return s;
  }
  return report(eph, &st.last, out);
}

Status EphemerisAssembler::add_inav(const SfrbxMessage& msg, SatId sat, AssemblerOutput* out) {
  if ((msg.version >= 2 && msg.sig_id != kSigGalE1b) || msg.num_words < kInavPageWords) {
    ++stats_.ignored;
    return Status::kUnsupported;
  }
  InavWord w;
  const Status ps = inav_page_to_word(msg.words, msg.num_words, &w);
  if (ps != Status::kOk) {
    ++stats_.bad_frames;
    return ps;
  }
  ++stats_.subframes;
  const int type = w.type();
  if (type < 1 || type > 5) return Status::kOk;  // other word types: almanac, GST-UTC, spare
  InavState& st = gal_[sat.prn - 1];
  st.word[type - 1] = w;
  st.have = static_cast<std::uint8_t>(st.have | (1u << (type - 1)));
  if (type != 5 || st.have != 0x1F) return Status::kOk;
  KeplerEphemeris eph;
  const Status s = inav_decode_ephemeris(st.word, sat, &eph);
  if (s != Status::kOk) {
    ++stats_.inconsistent;
    return s;
  }
  return report(eph, &st.last, out);
}

}  // namespace skyray::hal
