// RXM-RAWX fixture (pyubx2, BSD-3) against the RINEX 3.04 that RTKLIB convbin
// wrote from the same bytes: every pseudorange, phase, Doppler and C/N0 must
// agree to the RINEX precision (3 decimals), satellite by satellite, signal by
// signal, and so must the half-cycle indicators and the epoch times.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/gnss/signals.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "tests/unit/hal_ubx/test_files.hpp"

namespace skyray::hal {
namespace {

struct RinexSignal {
  std::string code;  // "1C", "2I"
  double pr = 0, cp = 0, dop = 0, snr = 0;
  int lli = 0;
};
struct RinexEpoch {
  int year, month, day, hour, minute;
  double second;
  std::map<std::string, std::vector<RinexSignal>> sats;  // "G11" -> signals in header order
};

double field(const std::string& line, std::size_t col, int* lli) {
  if (col >= line.size()) return 0.0;
  const std::string num = line.substr(col, 14);
  if (lli != nullptr) *lli = (col + 14 < line.size() && line[col + 14] != ' ') ? line[col + 14] - '0' : 0;
  return num.find_first_not_of(' ') == std::string::npos ? 0.0 : std::stod(num);
}

std::vector<RinexEpoch> read_obs(const std::string& path, std::map<char, std::vector<std::string>>* types) {
  const auto lines = test::read_lines(path);
  std::vector<RinexEpoch> out;
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.find("SYS / # / OBS TYPES") != std::string::npos) {
      const int n = std::stoi(l.substr(3, 3));
      for (int k = 0; k < n; ++k) (*types)[l[0]].push_back(l.substr(7 + 4 * static_cast<std::size_t>(k), 3));
    }
    if (l.find("END OF HEADER") != std::string::npos) {
      ++i;
      break;
    }
  }
  while (i < lines.size()) {
    const std::string& h = lines[i];
    if (h.empty() || h[0] != '>') {
      ++i;
      continue;
    }
    RinexEpoch e{std::stoi(h.substr(2, 4)), std::stoi(h.substr(7, 2)), std::stoi(h.substr(10, 2)),
                 std::stoi(h.substr(13, 2)), std::stoi(h.substr(16, 2)), std::stod(h.substr(18, 11)), {}};
    const int nsat = std::stoi(h.substr(32, 3));
    for (int s = 0; s < nsat; ++s) {
      const std::string& l = lines[i + 1 + static_cast<std::size_t>(s)];
      const auto& t = (*types)[l[0]];
      std::vector<RinexSignal> sig(t.size() / 4);
      for (std::size_t k = 0; k < t.size(); ++k) {
        RinexSignal& g = sig[k / 4];
        g.code = t[k].substr(1, 2);
        int lli = 0;
        const double v = field(l, 3 + 16 * k, &lli);
        switch (t[k][0]) {
          case 'C': g.pr = v; break;
          case 'L': g.cp = v; g.lli = lli; break;
          case 'D': g.dop = v; break;
          case 'S': g.snr = v; break;
        }
      }
      e.sats[l.substr(0, 3)] = sig;
    }
    out.push_back(e);
    i += 1 + static_cast<std::size_t>(nsat);
  }
  return out;
}

struct EpochSink : UbxMessageSink {
  std::vector<ObsEpoch> epochs;
  int rawx = 0;
  void on_rawx(const RawxMessage&) override { ++rawx; }
  void on_obs_epoch(const ObsEpoch& e) override { epochs.push_back(e); }
};

TEST(RawxRealData, MatchesRtklibConvbinRinexSignalBySignal) {
  std::map<char, std::vector<std::string>> types;
  const auto ref = read_obs(test::rawx_fixture("pygpsdata-RXMRAWX.obs"), &types);
  ASSERT_EQ(ref.size(), 14u);  // PROVENANCE.md: 14 epochs
  const auto bytes = test::read_binary(test::rawx_fixture("pygpsdata-RXMRAWX.ubx"));
  ASSERT_EQ(bytes.size(), 10384u);

  EpochSink sink;
  auto* dec = new UbxDecoder(&sink);
  dec->feed(bytes.data(), bytes.size());
  EXPECT_EQ(sink.rawx, 14);
  EXPECT_EQ(dec->framer_stats().frames_ok, 14u);
  EXPECT_EQ(dec->framer_stats().bytes_skipped, 0u);
  ASSERT_EQ(sink.epochs.size(), ref.size());

  int signals = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const RinexEpoch& r = ref[k];
    const ObsEpoch& e = sink.epochs[k];
    SCOPED_TRACE(testing::Message() << "epoch " << k);
    const GnssTime t_ref = from_calendar(r.year, r.month, r.day, r.hour, r.minute, r.second);
    EXPECT_NEAR(diff_s(e.time, t_ref), 0.0, 1e-7);
    ASSERT_EQ(static_cast<std::size_t>(e.n), r.sats.size());
    for (int s = 0; s < e.n; ++s) {
      char name[4];
      e.sats[s].sat.to_rinex(name);
      const auto it = r.sats.find(name);
      ASSERT_NE(it, r.sats.end()) << name;
      for (const RinexSignal& g : it->second) {
        const SignalCode code{g.code[0], g.code[1]};
        const int slot = frequency_slot(e.sats[s].sat.sys, code.band);
        ASSERT_GE(slot, 0);
        const SignalObs& o = e.sats[s].sig[slot];
        SCOPED_TRACE(testing::Message() << name << " " << g.code);
        EXPECT_EQ(o.code.band, code.band);
        EXPECT_EQ(o.code.attr, code.attr);
        // RINEX prints F14.3: equal to within half the last digit.
        EXPECT_NEAR(o.pr_m, g.pr, 0.0005 + 1e-9);
        EXPECT_NEAR(o.cp_cyc, g.cp, 0.0005 + 1e-9);
        EXPECT_NEAR(o.dop_hz, g.dop, 0.0005 + 1e-9);
        EXPECT_NEAR(o.cn0_dbhz, g.snr, 0.0005);
        // Half-cycle flag (LLI bit 1) comes from trkStat alone and must match.
        // The slip bit (bit 0) is not compared: convbin reads the file twice and
        // carries lock-time state from the first pass into the second (see
        // docs/hal-ubx.md), which a streaming decoder cannot reproduce.
        EXPECT_EQ(o.lli & 2, g.lli & 2);
        ++signals;
      }
    }
  }
  EXPECT_GT(signals, 14 * 20 - 1);

  // GLONASS channels learnt from freqId equal the header's "GLONASS SLOT / FRQ #" line.
  int glo = 0;
  for (const auto& l : test::read_lines(test::rawx_fixture("pygpsdata-RXMRAWX.obs"))) {
    if (l.find("GLONASS SLOT / FRQ #") == std::string::npos) continue;
    const int n = std::stoi(l.substr(0, 3));
    for (int k = 0; k < n && k < 8; ++k) {
      const std::string item = l.substr(4 + 7 * static_cast<std::size_t>(k), 7);  // "R01  1 "
      const int slot = std::stoi(item.substr(1, 2));
      const int fcn = std::stoi(item.substr(3, 3));
      EXPECT_EQ(dec->converter().glonass_fcn(slot), fcn) << item;
      ++glo;
    }
  }
  EXPECT_EQ(glo, 8);
  EXPECT_EQ(dec->converter().glonass_fcn(5), RawxObsConverter::kUnknownGlonassFcn);
  delete dec;
}

TEST(RawxRealData, FieldsOfFirstMeasurementAsInThePayloadBytes) {
  // Hand-read from the first frame of the fixture (xxd): rcvTow 223793.0,
  // week 2327 (0x0917), leapS 18, numMeas 23, recStat 1, version 1.
  const auto bytes = test::read_binary(test::rawx_fixture("pygpsdata-RXMRAWX.ubx"));
  ASSERT_GT(bytes.size(), 760u);
  EXPECT_EQ(bytes[0], 0xB5);
  EXPECT_EQ(bytes[6 + 8], 0x17);
  EXPECT_EQ(bytes[6 + 9], 0x09);
  RawxMessage* m = new RawxMessage;
  ASSERT_EQ(decode_rxm_rawx(bytes.data() + 6, 752, m), Status::kOk);
  EXPECT_EQ(m->rcv_tow_s, 223793.0);
  EXPECT_EQ(m->week, 2327);
  EXPECT_EQ(m->leap_s, 18);
  EXPECT_EQ(m->num_meas, 23);
  EXPECT_EQ(m->rec_stat, 1);
  EXPECT_EQ(m->version, 1);
  // numMeas larger than the length allows is malformed.
  EXPECT_EQ(decode_rxm_rawx(bytes.data() + 6, 752 - 32, m), Status::kMalformed);
  delete m;
}

}  // namespace
}  // namespace skyray::hal
