// Real-data test: the six MTi-300 "golden packets" of xsens-mti300-packets
// (Apache-2.0, Scottapotamas/xsens-mti docs/mtmanager_packets.md). Each raw
// MTData2 payload is framed as the PROVENANCE says (FA FF 36 LEN ... CS),
// run through the framer and decoder, and every field compared with the
// value MT Manager printed in the "Decoded Info" block (parsed from the
// file here, so the expectations are MT Manager's, not ours).
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/hal_sensors/sensor_test_io.hpp"

namespace {

using namespace skyray;

struct GoldenPacket {
  std::vector<std::uint8_t> payload;
  std::string decoded;  ///< MT Manager's text
};

std::vector<GoldenPacket> load_golden() {
  const std::string md = test::read_text(test::shared_data("xsens-mti300-packets/mtmanager_packets.md"));
  std::vector<GoldenPacket> out;
  std::size_t p = 0;
  while ((p = md.find("## Raw Data", p)) != std::string::npos) {
    const std::size_t a = md.find("```", p) + 3;
    const std::size_t b = md.find("```", a);
    const std::size_t c = md.find("## Decoded Info", b);
    const std::size_t d = md.find("```", c) + 3;
    const std::size_t e = md.find("```", d);
    GoldenPacket g;
    g.payload = test::parse_hex(md.substr(a, b - a));
    g.decoded = md.substr(d, e - d);
    out.push_back(g);
    p = e;
  }
  return out;
}

std::vector<std::uint8_t> frame_mtdata2(const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> f = {0xFA, 0xFF, 0x36};
  if (payload.size() < 0xFF) {
    f.push_back(static_cast<std::uint8_t>(payload.size()));
  } else {
    f.push_back(0xFF);
    f.push_back(static_cast<std::uint8_t>(payload.size() >> 8));
    f.push_back(static_cast<std::uint8_t>(payload.size()));
  }
  f.insert(f.end(), payload.begin(), payload.end());
  unsigned sum = 0;
  for (std::size_t i = 1; i < f.size(); ++i) sum += f[i];
  f.push_back(static_cast<std::uint8_t>(0x100 - (sum & 0xFF)));
  return f;
}

// "label: number" inside the item named `item` of MT Manager's text.
bool field(const std::string& text, const std::string& item, const std::string& label, double& value) {
  const std::size_t i = text.find("(" + item);
  if (i == std::string::npos) return false;
  const std::size_t end = text.find("))", i);
  const std::string part = text.substr(i, end == std::string::npos ? std::string::npos : end - i + 1);
  const std::regex re(label + ":\\s*(-?[0-9.]+)");
  std::smatch m;
  if (!std::regex_search(part, m, re)) return false;
  value = std::stod(m[1]);
  return true;
}

// "(Name, N bytes, value)" for integer items.
bool int_item(const std::string& text, const std::string& item, std::string& value) {
  const std::regex re("\\(" + item + ", [0-9]+ bytes, ([0-9A-Za-z: ]+)\\)");
  std::smatch m;
  if (!std::regex_search(text, m, re)) return false;
  value = m[1];
  return true;
}

// MT Manager prints 8 decimals of a float32: allow the print rounding.
constexpr double kPrintTol = 1e-8;

void expect_vec(const std::string& text, const std::string& item, const std::vector<std::string>& labels,
                const double* ours, double scale = 1.0) {
  for (std::size_t k = 0; k < labels.size(); ++k) {
    double v = 0;
    ASSERT_TRUE(field(text, item, labels[k], v)) << item << " " << labels[k];
    EXPECT_NEAR(ours[k] * scale, v, kPrintTol + 1e-9 * std::fabs(v)) << item << " " << labels[k];
  }
}

TEST(XsensGolden, EveryFieldMatchesMtManager) {
  const auto golden = load_golden();
  ASSERT_EQ(golden.size(), 6u) << "missing shared data";
  // "Size" lines of the document, decimal and hex; they disagree for examples
  // 4 ("147 - 0x92") and 6 ("38 - 0x24"), so the payload must equal one of them.
  const std::size_t stated_sizes[6][2] = {{139, 0x8B}, {132, 0x84}, {117, 117}, {147, 0x92}, {0, 0}, {38, 0x24}};
  for (std::size_t n = 0; n < golden.size(); ++n) {
    SCOPED_TRACE("packet example " + std::to_string(n + 1));
    const GoldenPacket& g = golden[n];
    if (stated_sizes[n][0] != 0) {
      EXPECT_TRUE(g.payload.size() == stated_sizes[n][0] || g.payload.size() == stated_sizes[n][1]) << g.payload.size();
    }
    const auto bytes = frame_mtdata2(g.payload);
    hal::XbusFramer<512> framer;
    hal::XbusFrame fr;
    bool ready = false;
    const std::size_t used = framer.consume(bytes.data(), bytes.size(), fr, ready);
    ASSERT_TRUE(ready);
    EXPECT_EQ(used, bytes.size());
    EXPECT_EQ(fr.bus_id, hal::kXbusBusIdMaster);
    EXPECT_EQ(fr.message_id, hal::kXbusMidMtData2);
    hal::MtData2 m;
    ASSERT_EQ(hal::decode_mtdata2(fr.data, fr.size, m), Status::kOk);
    EXPECT_EQ(m.unknown_items, 0u);

    // Number of items MT Manager listed = number of presence bits we set.
    std::size_t items = 0;
    for (std::size_t i = 0; (i = g.decoded.find(" bytes,", i)) != std::string::npos; ++i) ++items;
    EXPECT_EQ(static_cast<std::size_t>(__builtin_popcount(m.present)), items);

    std::string s;
    ASSERT_TRUE(int_item(g.decoded, "PacketCounter", s));
    EXPECT_EQ(m.packet_counter, std::stoul(s));
    ASSERT_TRUE(int_item(g.decoded, "SampleTimeFine", s));
    EXPECT_EQ(m.sample_time_fine, std::stoul(s));
    ASSERT_TRUE(int_item(g.decoded, "StatusWord", s));
    EXPECT_EQ(m.status_word, std::stoul(s, nullptr, 2));
    ASSERT_TRUE(m.present & hal::kXsQuaternion);
    EXPECT_EQ(m.orientation_frame, hal::XsensCoordinates::kEnu);  // "Quaternion|Float|ENU"
    expect_vec(g.decoded, "Quaternion", {"q0", "q1", "q2", "q3"}, m.quaternion);
    if (g.decoded.find("(Acceleration") != std::string::npos) {
      expect_vec(g.decoded, "Acceleration", {"accX", "accY", "accZ"}, m.acceleration_mps2);
      expect_vec(g.decoded, "DeltaV", {"x", "y", "z"}, m.delta_v_mps);
      expect_vec(g.decoded, "FreeAcceleration", {"freeAccX", "freeAccY", "freeAccZ"}, m.free_acceleration_mps2);
      expect_vec(g.decoded, "RateOfTurn", {"gyrX", "gyrY", "gyrZ"}, m.rate_of_turn_radps);
      expect_vec(g.decoded, "DeltaQ", {"q0", "q1", "q2", "q3"}, m.delta_q);
    } else {
      EXPECT_FALSE(m.present & hal::kXsAcceleration);
    }
    EXPECT_EQ((m.present & hal::kXsMagneticField) != 0, g.decoded.find("(MagneticField") != std::string::npos);
    if (m.present & hal::kXsMagneticField) {
      expect_vec(g.decoded, "MagneticField", {"magX", "magY", "magZ"}, m.magnetic_field_au);
    }
    EXPECT_EQ((m.present & hal::kXsTemperature) != 0, g.decoded.find("(Temperature") != std::string::npos);
    if (m.present & hal::kXsTemperature) {
      expect_vec(g.decoded, "Temperature", {"Temp"}, &m.temperature_degc);
    }
    EXPECT_EQ((m.present & hal::kXsBaroPressure) != 0, g.decoded.find("(BaroPressure") != std::string::npos);
    if (m.present & hal::kXsBaroPressure) {
      double pa = 0;
      ASSERT_TRUE(field(g.decoded, "BaroPressure", "Pressure", pa));
      EXPECT_EQ(m.baro_pressure_pa, static_cast<std::uint32_t>(pa));
    }
  }
}

// The document's configuration-response section lists complete framed
// messages with their checksums: those must pass our checksum as they are.
TEST(XsensGolden, DocumentChecksumsAcceptedAsIs) {
  // GoToConfigAck (0x31): FA FF 31 00 D0; InitMTResults (0x03): 04 bytes + 8C.
  const std::vector<std::uint8_t> bytes = {0xFA, 0xFF, 0x31, 0x00, 0xD0, 0xFA, 0xFF, 0x03, 0x04,
                                           0x03, 0x70, 0x03, 0xF8, 0x8C};
  hal::XbusFramer<64> framer;
  std::size_t pos = 0;
  std::vector<std::uint8_t> mids;
  while (pos < bytes.size()) {
    hal::XbusFrame fr;
    bool ready = false;
    pos += framer.consume(bytes.data() + pos, bytes.size() - pos, fr, ready);
    if (ready) mids.push_back(fr.message_id);
  }
  EXPECT_EQ(mids, (std::vector<std::uint8_t>{0x31, 0x03}));
  EXPECT_EQ(framer.counters().bad_checksum, 0u);
}

}  // namespace
