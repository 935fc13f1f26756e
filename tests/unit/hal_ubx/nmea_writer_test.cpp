// NMEA writers against the widely published example sentences (e.g. the
// NMEA 0183 descriptions by Dale DePriest) and their checksums *47 and *6A.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hal/nmea/nmea_writer.hpp"

namespace skyray::hal {
namespace {

NmeaFormat classic() {
  NmeaFormat f;
  f.time_decimals = 0;
  f.minute_decimals = 3;
  return f;
}

TEST(Nmea, ChecksumOfPublishedSentences) {
  EXPECT_EQ(nmea_checksum("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"), 0x47);
  EXPECT_EQ(nmea_checksum("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A"), 0x6A);
}

TEST(Nmea, GgaReproducesPublishedSentence) {
  GgaFields g;
  g.utc = {1994, 3, 23, 12, 35, 19.0};
  g.lat_deg = 48.0 + 7.038 / 60.0;
  g.lon_deg = 11.0 + 31.0 / 60.0;
  g.quality = 1;
  g.num_sats = 8;
  g.hdop = 0.9;
  g.alt_msl_m = 545.4;
  g.geoid_sep_m = 46.9;
  char buf[kNmeaMaxSentence + 1];
  const auto n = write_gga(g, classic(), buf, sizeof buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(std::string(buf), "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n");
  EXPECT_EQ(n.value(), std::strlen(buf));
}

TEST(Nmea, RmcReproducesPublishedSentence) {
  RmcFields r;
  r.utc = {1994, 3, 23, 12, 35, 19.0};
  r.valid = true;
  r.lat_deg = 48.0 + 7.038 / 60.0;
  r.lon_deg = 11.0 + 31.0 / 60.0;
  r.speed_knots = 22.4;
  r.course_deg = 84.4;
  r.has_mag_var = true;
  r.mag_var_deg = -3.1;
  char buf[kNmeaMaxSentence + 1];
  ASSERT_TRUE(write_rmc(r, classic(), buf, sizeof buf).ok());
  EXPECT_EQ(std::string(buf), "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\r\n");
}

TEST(Nmea, SouthWestRoundingAndSmallBuffer) {
  GgaFields g;
  g.utc = {2019, 4, 28, 23, 59, 59.999};  // rounds to the next day's 00:00:00.00
  g.lat_deg = -(22.0 + 59.9999999 / 60.0);  // 59.9999999' rounds up to the next degree
  g.lon_deg = -114.5;
  NmeaFormat f;  // 2 time decimals, 5 minute decimals
  char buf[kNmeaMaxSentence + 1];
  ASSERT_TRUE(write_gga(g, f, buf, sizeof buf).ok());
  const std::string s(buf);
  EXPECT_EQ(s.substr(0, 47), "$GPGGA,000000.00,2300.00000,S,11430.00000,W,0,0");
  EXPECT_FALSE(write_gga(g, f, buf, 20).ok());
}

}  // namespace
}  // namespace skyray::hal
