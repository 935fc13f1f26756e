#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/geo/wgs84.hpp"
#include "hal/nmea/nmea_writer.hpp"
#include "ports/io/nmea_output.hpp"

namespace skyray::ports {
namespace {

TEST(NmeaOutput, GgaRmcFromSolution) {
  SppSolution sol;
  sol.converged = true;
  sol.status = Status::kOk;
  sol.n_used = 7;
  sol.dops.hdop = 1.16;
  // GSI 0759 at GPST 2005-04-02 00:00:00 = UTC 2005-04-01 23:59:47 (13 leap seconds).
  sol.time = from_calendar(2005, 4, 2, 0, 0, 0.0);
  const Geodetic g{35.160875039 * kDegToRad, 139.613837253 * kDegToRad, 70.15};
  sol.pos_ecef_m = geodetic_to_ecef(g);
  // 10 m/s due east.
  sol.velocity_ok = true;
  sol.vel_ecef_mps = ecef_to_enu_rotation(g).transpose() * Eigen::Vector3d(10.0, 0.0, 0.0);
  std::string s;
  ASSERT_TRUE(format_nmea(sol, &s));
  const std::size_t nl = s.find('\n');
  const std::string gga = s.substr(0, nl + 1), rmc = s.substr(nl + 1);
  EXPECT_EQ(gga.rfind("$GNGGA,235947.00,3509.65250,N,13936.83024,E,1,07,1.2,70.2,M,0.0,M,,*", 0), 0u) << gga;
  EXPECT_EQ(rmc.rfind("$GNRMC,235947.00,A,3509.65250,N,13936.83024,E,019.4,090.0,010405,", 0), 0u) << rmc;
  // The checksum after '*' is the XOR of the body.
  for (const std::string& line : {gga, rmc}) {
    const std::size_t star = line.find('*');
    unsigned cs = 0;
    std::sscanf(line.c_str() + star + 1, "%2x", &cs);
    EXPECT_EQ(cs, hal::nmea_checksum(line.c_str()));
  }
  sol.converged = false;
  EXPECT_FALSE(format_nmea(sol, &s));
}

}  // namespace
}  // namespace skyray::ports
