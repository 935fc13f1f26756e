#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "ports/dataset/dataset_config.hpp"

namespace skyray::ports {
namespace {

const char* kGood = R"(format: skyray-dataset/1
name: tst-drive-2
enu_origin: {lat_deg: 22.3, lon_deg: 114.17, height_m: 10.0}
gnss:
  obs: gnss/obs.rnx
  nav: [gnss/nav.rnx, gnss/nav_bds.rnx]
lidar:
  frames: lidar/frames.csv
attitude: ahrs/attitude.csv
odometry: odom/poses.tum
extrinsics:
  lidar_to_body: {quat_wxyz: [1, 0, 0, 0], translation_m: [0.1, 0, 1.8]}
  antenna_in_body_m: [0, 0, 2.0]
truth: truth/truth.csv
nlos_truth: truth/nlos.csv
)";

TEST(DatasetConfig, ParsesTheDocumentedExample) {
  DatasetConfig c;
  ParseError err;
  ASSERT_TRUE(parse_dataset_config(kGood, "dataset.yaml", "/data/d1", false, &c, &err)) << err.to_string();
  EXPECT_EQ(c.name, "tst-drive-2");
  ASSERT_TRUE(c.enu_origin.has_value());
  EXPECT_DOUBLE_EQ(c.enu_origin->lon_deg, 114.17);
  EXPECT_EQ(c.gnss_obs, "/data/d1/gnss/obs.rnx");
  ASSERT_EQ(c.gnss_nav.size(), 2u);
  EXPECT_EQ(c.gnss_nav[1], "/data/d1/gnss/nav_bds.rnx");
  EXPECT_EQ(c.lidar_frames, "/data/d1/lidar/frames.csv");
  EXPECT_DOUBLE_EQ(c.extrinsics.lidar_in_body_m[2], 1.8);
  EXPECT_DOUBLE_EQ(c.extrinsics.antenna_in_body_m[2], 2.0);
  EXPECT_EQ(c.nlos_truth, "/data/d1/truth/nlos.csv");
  EXPECT_TRUE(c.warnings.empty());
}

TEST(DatasetConfig, UnknownKeysWarnOrFailUnderStrict) {
  const std::string text = std::string(kGood) + "colour: blue\n";
  DatasetConfig c;
  ParseError err;
  ASSERT_TRUE(parse_dataset_config(text, "d.yaml", "/x", false, &c, &err));
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("colour"), std::string::npos);
  EXPECT_FALSE(parse_dataset_config(text, "d.yaml", "/x", true, &c, &err));
  EXPECT_EQ(err.line, 16);
  EXPECT_EQ(err.field, "colour");
}

TEST(DatasetConfig, BadInputsNameLineAndField) {
  struct Case {
    const char* text;
    const char* field;
  } cases[] = {
      {"", ""},
      {"format: skyray-dataset/2\ngnss: {obs: a, nav: b}\n", "format"},
      {"gnss: {obs: a, nav: b}\n", "format"},
      {"format: skyray-dataset/1\n", "gnss"},
      {"format: skyray-dataset/1\ngnss: {obs: a}\n", "gnss"},
      {"format: skyray-dataset/1\ngnss: {obs: a, nav: b}\nenu_origin: {lat_deg: .nan, lon_deg: 1, height_m: 0}\n",
       "enu_origin.lat_deg"},
      {"format: skyray-dataset/1\ngnss: {obs: a, nav: b}\nextrinsics:\n  lidar_to_body: {quat_wxyz: [2, 0, 0, 0], "
       "translation_m: [0, 0, 0]}\n",
       "extrinsics.lidar_to_body.quat_wxyz"},
      {"format: skyray-dataset/1\ngnss: {obs: a, nav: b}\nextrinsics:\n  antenna_in_body_m: [0, 0]\n",
       "extrinsics.antenna_in_body_m"},
      {"format: [unclosed\n", ""},
      {"- just\n- a list\n", ""},
      {"format: skyray-dataset/1\ngnss: {obs: a, nav: b}\nlidar: {model: HDL-64E}\n", "lidar.model"},
  };
  for (const Case& k : cases) {
    DatasetConfig c;
    ParseError err;
    EXPECT_FALSE(parse_dataset_config(k.text, "d.yaml", "/x", false, &c, &err)) << k.text;
    EXPECT_TRUE(err.set);
    EXPECT_EQ(err.field, k.field) << k.text << " -> " << err.to_string();
  }
}

// The raw-stream keys (gnss.ubx, lidar.pcap + model, xsens): each one or its
// decoded-file form, never both, and the stream file must exist.
TEST(DatasetConfig, RawStreamKeysAreExclusiveAndMustExist) {
  const std::string dir = ::testing::TempDir();
  for (const char* f : {"raw.ubx", "drive.pcap", "mt.bin"}) {
    std::FILE* fp = std::fopen((dir + "/" + f).c_str(), "wb");
    ASSERT_NE(fp, nullptr);
    std::fclose(fp);
  }
  const std::string good =
      "format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nlidar: {pcap: drive.pcap, model: VLP-16}\nxsens: mt.bin\n"
      "odometry: o.tum\n";
  DatasetConfig c;
  ParseError err;
  ASSERT_TRUE(parse_dataset_config(good, "d.yaml", dir, true, &c, &err)) << err.to_string();
  EXPECT_EQ(c.gnss_ubx, dir + "/raw.ubx");
  EXPECT_TRUE(c.gnss_obs.empty());
  EXPECT_EQ(c.lidar_pcap, dir + "/drive.pcap");
  EXPECT_EQ(c.lidar_model, "VLP-16");
  EXPECT_EQ(c.xsens, dir + "/mt.bin");
  EXPECT_TRUE(c.attitude.empty());

  struct Case {
    std::string text;
    const char* field;
    const char* says;
  } cases[] = {
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx, obs: a, nav: b}\n", "gnss.ubx", "not both"},
      {"format: skyray-dataset/1\ngnss: {ubx: missing.ubx}\n", "gnss.ubx", "file not found"},
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nlidar: {frames: f.csv, pcap: drive.pcap, model: VLP-16}\n",
       "lidar.pcap", "not both"},
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nlidar: {pcap: drive.pcap}\n", "lidar.model", "required"},
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nlidar: {frames: f.csv, model: VLP-16}\n", "lidar.model",
       "only used with"},
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nlidar: {}\n", "lidar", "needs frames or pcap"},
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nlidar: {pcap: gone.pcap, model: HDL-32E}\n", "lidar.pcap",
       "file not found"},
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nattitude: a.csv\nxsens: mt.bin\n", "xsens", "not both"},
      {"format: skyray-dataset/1\ngnss: {ubx: raw.ubx}\nxsens: nothing.bin\n", "xsens", "file not found"},
  };
  for (const Case& k : cases) {
    ParseError e;
    EXPECT_FALSE(parse_dataset_config(k.text, "d.yaml", dir, false, &c, &e)) << k.text;
    EXPECT_EQ(e.field, k.field) << k.text << " -> " << e.to_string();
    EXPECT_NE(e.message.find(k.says), std::string::npos) << e.to_string();
    EXPECT_GT(e.line, 1) << e.to_string();
  }
}

}  // namespace
}  // namespace skyray::ports
