// The PCD reader hands out the per-point `time` field (seconds after the sweep
// start) that motion compensation needs, in binary (simulator layout: x y z
// intensity F4, ring U2, time F4) and ascii files, and nothing when absent.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "ports/lidar_io/point_file_reader.hpp"

namespace skyray::ports {
namespace {

void put_f32(std::string* b, float v) {
  char c[4];
  std::memcpy(c, &v, 4);
  b->append(c, 4);
}

TEST(PcdPointTime, BinaryWithRingAndTime) {
  std::string b =
      "VERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    put_f32(&b, 1.0f + static_cast<float>(i));
    put_f32(&b, 2.0f);
    put_f32(&b, 3.0f);
    put_f32(&b, 50.0f);
    b.append(std::string("\x07\x00", 2));
    put_f32(&b, 0.025f + 0.05f * static_cast<float>(i));
  }
  std::vector<LidarPoint> pts;
  std::vector<float> t;
  ParseError err;
  ASSERT_TRUE(parse_pcd(b, "t.pcd", &pts, &err, &t)) << err.to_string();
  ASSERT_EQ(pts.size(), 2u);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_FLOAT_EQ(pts[1].x_m, 2.0f);
  EXPECT_FLOAT_EQ(t[0], 0.025f);
  EXPECT_FLOAT_EQ(t[1], 0.075f);
}

TEST(PcdPointTime, AsciiWithTimeAndWithout) {
  const std::string with =
      "FIELDS x y z time\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 0.0625\n";
  const std::string without = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  std::vector<LidarPoint> pts;
  std::vector<float> t = {9.0f};
  ParseError err;
  ASSERT_TRUE(parse_pcd(with, "a.pcd", &pts, &err, &t)) << err.to_string();
  ASSERT_EQ(t.size(), 1u);
  EXPECT_FLOAT_EQ(t[0], 0.0625f);
  ASSERT_TRUE(parse_pcd(without, "b.pcd", &pts, &err, &t)) << err.to_string();
  EXPECT_TRUE(t.empty());
  EXPECT_EQ(pts.size(), 1u);
}

}  // namespace
}  // namespace skyray::ports
