// `skyray decode ubx` side files (cli.md: file.ephemeris.csv, file.pvt.csv next
// to the main CSV) on a stream made from the bundled GEONET RINEX: every
// ephemeris sent as SFRBX subframes comes back, with the RINEX navigation
// file's values to within the LNAV broadcast resolution (IS-GPS-200 Table
// 20-III), and a NAV-PVT frame comes back with its fields.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <string>

#include "hal/ubx/nav_pvt.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/cli_decode/cli_run.hpp"
#include "tests/unit/posix/ubx_stream_from_rinex.hpp"

namespace {

using namespace skyray;
using namespace skyray::test;

TEST(DecodeUbx, EphemerisAndPvtSideFiles) {
  const std::string obs = bundled_data("rtklib-test-rinex/07590920.05o");
  const std::string navf = bundled_data("rtklib-test-rinex/07590920.05n");
  UbxStream s = ubx_stream_from_rinex(obs, navf);
  ASSERT_TRUE(s.error.empty()) << s.error;
  ASSERT_GT(s.ephemerides, 10);
  // One NAV-PVT (2005-04-02 00:10:00 UTC, at the station).
  hal::NavPvt pvt;
  pvt.itow_ms = 518400000u + 600000u + 13000u;  // Saturday 00:10:13 GPST
  pvt.year = 2005;
  pvt.month = 4;
  pvt.day = 2;
  pvt.hour = 0;
  pvt.minute = 10;
  pvt.valid = 0x07;
  pvt.fix_type = hal::PvtFixType::k3D;
  pvt.flags = 0x01;
  pvt.num_sv = 8;
  pvt.lat_deg = 35.1608753;
  pvt.lon_deg = 139.6138331;
  pvt.height_m = 70.123;
  pvt.h_acc_m = 2.5;
  pvt.pdop = 1.85;
  std::uint8_t payload[hal::kNavPvtBytes];
  const auto n = hal::encode_nav_pvt(pvt, payload, sizeof payload);
  ASSERT_TRUE(n.ok());
  append_frame(&s.bytes, 0x01, 0x07, payload, n.value());

  const auto in = temp_path("geonet.ubx");
  std::ofstream(in, std::ios::binary).write(reinterpret_cast<const char*>(s.bytes.data()), static_cast<std::streamsize>(s.bytes.size()));
  const auto out = temp_path("geonet.csv");
  const CliResult r = run_cli("decode ubx '" + in.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;

  const Csv main = read_csv(out);
  EXPECT_GT(main.rows.size(), 120u * 5u);  // >= 5 GPS satellites per epoch
  const Csv eph = read_csv(temp_path("geonet.ephemeris.csv"));
  ASSERT_EQ(static_cast<int>(eph.rows.size()), s.ephemerides);

  ports::NavData nav;
  ports::ParseError err;
  ASSERT_TRUE(ports::read_rinex_nav(navf, &nav, &err));
  std::map<std::string, const KeplerEphemeris*> by_key;  // "G05|toe"
  for (const auto& e : nav.eph) {
    char name[4];
    e.sat.to_rinex(name);
    by_key[std::string(name) + "|" + std::to_string(std::llround(e.toe.to_seconds()))] = &e;
  }
  const int c_sat = eph.col("sat"), c_toe = eph.col("toe_s"), c_sqrta = eph.col("sqrt_a"), c_e = eph.col("e"),
            c_af0 = eph.col("af0_s"), c_iode = eph.col("iode"), c_m0 = eph.col("m0_rad");
  ASSERT_GE(c_sat, 0);
  ASSERT_GE(c_m0, 0);
  for (const auto& row : eph.rows) {
    const auto it = by_key.find(row[static_cast<std::size_t>(c_sat)] + "|" + std::to_string(std::llround(std::stod(row[static_cast<std::size_t>(c_toe)]))));
    ASSERT_NE(it, by_key.end()) << row[0] << " toe " << row[static_cast<std::size_t>(c_toe)];
    const KeplerEphemeris& e = *it->second;
    EXPECT_EQ(std::stoi(row[static_cast<std::size_t>(c_iode)]), e.iode);
    EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(c_sqrta)]), e.sqrt_a, std::ldexp(1.0, -19));
    EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(c_e)]), e.e, std::ldexp(1.0, -33));
    EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(c_af0)]), e.af0_s, std::ldexp(1.0, -31));
    EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(c_m0)]), e.m0_rad, std::ldexp(1.0, -31) * 3.1415926535897932);
  }

  const Csv p = read_csv(temp_path("geonet.pvt.csv"));
  ASSERT_EQ(p.rows.size(), 1u);
  const auto& row = p.rows[0];
  EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(p.col("lat_deg"))]), 35.1608753, 1e-7);
  EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(p.col("lon_deg"))]), 139.6138331, 1e-7);
  EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(p.col("height_m"))]), 70.123, 0.001);
  EXPECT_EQ(row[static_cast<std::size_t>(p.col("num_sv"))], "8");
  EXPECT_EQ(row[static_cast<std::size_t>(p.col("gnss_fix_ok"))], "1");
  // 2005-04-02 00:10:00 UTC = GPS week 1316, Saturday, + 13 leap seconds
  // (IERS Bulletin C: GPST - UTC = 13 s from 1999 to 2005-12-31).
  EXPECT_NEAR(std::stod(row[0]), 1316.0 * 604800.0 + 6 * 86400.0 + 600.0 + 13.0, 1e-3);
}

}  // namespace
