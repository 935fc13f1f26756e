// The ECU position path end to end on the BSD-licensed GEONET sample
// (tests/data/rtklib-test-rinex, station 0759, GPS L1, 120 epochs): RINEX ->
// UBX stream (ports/tools UbxStreamWriter) -> UbxDecoder, fed in odd-sized
// chunks -> UbxPositionEngine. Reference: RTKLIB 2.4.3 b34 rnx2rtkp positions
// of the same files (shared data rtklib-test-rinex/rtklib_spp_07590920.pos,
// produced with the folder's spp.conf: RTKLIB weighting, gate, 15 deg mask,
// broadcast iono, Saastamoinen).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "core/gnss/ephemeris_select.hpp"
#include "hal/app/ubx_position_engine.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "ports/tools/ubx_stream_writer.hpp"
#include "tests/common/test_data.hpp"

namespace skyray::hal {
namespace {

const std::string kRinex = std::string(SKYRAY_SOURCE_DIR) + "/tests/data/rtklib-test-rinex/07590920.05";

/// RTKLIB ECEF .pos: GPST seconds since 1980 -> position.
std::map<std::int64_t, Eigen::Vector3d> read_ecef_pos(const std::string& path) {
  std::map<std::int64_t, Eigen::Vector3d> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    int week = 0, q = 0;
    double tow = 0, x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(), "%d %lf %lf %lf %lf %d", &week, &tow, &x, &y, &z, &q) == 6)
      out[static_cast<std::int64_t>(week) * 604800 + std::llround(tow)] = Eigen::Vector3d(x, y, z);
  }
  return out;
}

/// Builds the stream the way rinex_to_ubx does (each ephemeris before its first use).
std::vector<std::uint8_t> ubx_stream(const std::string& obs, const std::vector<std::string>& navs, int* epochs) {
  ports::ParseError err;
  ports::NavData nav;
  for (const auto& n : navs) EXPECT_TRUE(ports::read_rinex_nav(n, &nav, &err)) << err.to_string();
  nav.finalize();
  const NavView view = nav.view();
  ports::RinexObsReader reader;
  EXPECT_TRUE(reader.open(obs, &err)) << err.to_string();
  tools::UbxStreamWriter w;
  std::vector<bool> sent(nav.eph.size(), false);
  auto epoch = std::make_unique<ObsEpoch>();
  *epochs = 0;
  while (reader.next(epoch.get(), &err)) {
    if (*epochs == 0) {
      auto empty = std::make_unique<ObsEpoch>();
      empty->time = add_s(epoch->time, -1.0);
      w.add_rawx(*empty, nav.leap_seconds);
      w.add_gps_klobuchar(nav.ion_gps, epoch->sats[0].sat.prn, epoch->time.tow_s());
    }
    for (int i = 0; i < epoch->n; ++i) {
      const int k = select_kepler(view, epoch->sats[i].sat, epoch->time, false);
      if (k >= 0 && !sent[static_cast<std::size_t>(k)]) {
        sent[static_cast<std::size_t>(k)] = true;
        EXPECT_EQ(w.add_ephemeris(nav.eph[static_cast<std::size_t>(k)]), Status::kOk);
      }
    }
    w.add_rawx(*epoch, nav.leap_seconds);
    ++*epochs;
  }
  EXPECT_FALSE(err.set) << err.to_string();
  return w.bytes();
}

struct Collect final : PositionOutput {
  std::map<std::int64_t, Eigen::Vector3d> solved;
  int reports = 0;
  void on_position(const PositionReport& r) override {
    ++reports;
    if (r.status == Status::kOk) solved[r.epoch_time.sec] = r.solution->pos_ecef_m;
  }
};

TEST(EcuEngineRealData, GeonetUbxStreamMatchesRtklibRnx2rtkp) {
  const auto ref = read_ecef_pos(test::shared_data("rtklib-test-rinex/rtklib_spp_07590920.pos"));
  ASSERT_EQ(ref.size(), 115u);  // PROVENANCE.md: 115 solved epochs of 120
  int epochs = 0;
  const std::vector<std::uint8_t> stream = ubx_stream(kRinex + "o", {kRinex + "n"}, &epochs);
  ASSERT_EQ(epochs, 120);

  Collect out;
  static UbxPositionEngine engine(PositionEngineConfig{}, &out);
  static UbxDecoder decoder(engine.sink());
  for (std::size_t i = 0, step = 1; i < stream.size(); i += step, step = step % 53 + 1)
    decoder.feed(stream.data() + i, std::min(step, stream.size() - i));
  decoder.flush();

  EXPECT_EQ(decoder.framer_stats().bad_checksum, 0u);
  EXPECT_EQ(decoder.stats().decode_errors, 0u);
  EXPECT_EQ(engine.stats().klobuchar, 1u);
  EXPECT_EQ(engine.ephemerides().stats().evicted, 0u);
  EXPECT_EQ(out.reports, 121);  // the empty lead-in RAWX + 120 epochs
  // The same epochs solved as RTKLIB, each within 3 mm. The host RINEX path
  // agrees with rnx2rtkp to 0.07 mm on these files; the UBX path adds the
  // round trip through broadcast resolution: the header's ION ALPHA/BETA are
  // printed with 4 digits and are not on the ICD grid (alpha0 = 12.004 LSB of
  // 2^-30 s is sent as 12), and the ephemerides come back as the exact
  // broadcast values instead of RINEX's 12-digit prints. Measured: 1.7 mm.
  EXPECT_EQ(out.solved.size(), ref.size());
  double worst_m = 0.0;
  for (const auto& [t, want] : ref) {
    const auto it = out.solved.find(t);
    ASSERT_NE(it, out.solved.end()) << "epoch " << t << " not solved";
    worst_m = std::max(worst_m, (it->second - want).norm());
  }
  EXPECT_LT(worst_m, 0.003);
  std::printf("worst 3D difference to rnx2rtkp over %zu epochs: %.5f m\n", ref.size(), worst_m);
}

/// RTKLIB lat/lon/height .pos -> ECEF (WGS84), keyed by GPST in 0.1 s.
std::map<std::int64_t, Eigen::Vector3d> read_llh_pos(const std::string& path) {
  std::map<std::int64_t, Eigen::Vector3d> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    int week = 0;
    double tow = 0, lat = 0, lon = 0, h = 0;
    if (std::sscanf(line.c_str(), "%d %lf %lf %lf %lf", &week, &tow, &lat, &lon, &h) != 5) continue;
    Geodetic g;
    g.lat_rad = lat * kDegToRad;
    g.lon_rad = lon * kDegToRad;
    g.height_m = h;
    out[std::llround((static_cast<double>(week) * 604800.0 + tow) * 10.0)] = geodetic_to_ecef(g);
  }
  return out;
}

// Hong Kong urban drive, u-blox M8T, GPS + BeiDou (D1 and D2 GEO ephemerides
// through SFRBX), against the rnx2rtkp solution stored with the shared data.
TEST(EcuEngineRealData, HongKongGpsBeidouUbxStreamMatchesRtklibRnx2rtkp) {
  const std::string d = test::shared_data("hk-tst-2019-m8t-drive/");
  const auto ref = read_llh_pos(d + "rtklib_spp.pos");
  ASSERT_EQ(ref.size(), 623u);
  int epochs = 0;
  const std::vector<std::uint8_t> stream =
      ubx_stream(d + "COM3_190428_124409.obs", {d + "hksc1180.19n", d + "hksc1180.19b"}, &epochs);
  ASSERT_EQ(epochs, 1760);
  struct Collect10 final : PositionOutput {
    std::map<std::int64_t, Eigen::Vector3d> solved;
    void on_position(const PositionReport& r) override {
      if (r.status == Status::kOk) solved[std::llround(r.epoch_time.to_seconds() * 10.0)] = r.solution->pos_ecef_m;
    }
  };
  static Collect10 out;
  PositionEngineConfig cfg;
  cfg.spp.systems = static_cast<SystemMask>(system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kBeidou));
  static UbxPositionEngine engine(cfg, &out);
  static UbxDecoder decoder(engine.sink());
  decoder.feed(stream.data(), stream.size());
  decoder.flush();
  EXPECT_EQ(decoder.stats().decode_errors, 0u);
  EXPECT_EQ(engine.ephemerides().stats().evicted, 0u);
  EXPECT_EQ(out.solved.size(), ref.size());
  double worst_m = 0.0;
  for (const auto& [t, want] : ref) {
    const auto it = out.solved.find(t);
    ASSERT_NE(it, out.solved.end()) << "epoch " << static_cast<double>(t) / 10.0 << " not solved";
    worst_m = std::max(worst_m, (it->second - want).norm());
  }
  // .pos prints 1e-9 deg (0.1 mm) and 0.1 mm height; measured 0.2 mm.
  EXPECT_LT(worst_m, 0.001);
  std::printf("worst 3D difference to rnx2rtkp over %zu epochs: %.5f m\n", ref.size(), worst_m);
}

}  // namespace
}  // namespace skyray::hal
