#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/gnss/kepler_orbit.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "tests/common/test_data.hpp"

namespace skyray::ports {
namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RinexObs, Geonet210FirstEpochValues) {
  RinexObsReader r;
  ParseError err;
  ASSERT_TRUE(r.open(test::bundled_data("rtklib-test-rinex/07590920.05o"), &err)) << err.to_string();
  auto e = std::make_unique<ObsEpoch>();
  ASSERT_TRUE(r.next(e.get(), &err));
  // " 05  4  2  0  0  0.0000000  0  8G 3G 7G 8G11G19G20G24G28", first record
  // "  55923622.160    24767686.375    43647388.2424   24767684.8224" (L1 C1 L2 P2).
  EXPECT_EQ(e->n, 8);
  EXPECT_EQ(e->sats[0].sat, (SatId{GnssSystem::kGps, 3}));
  EXPECT_DOUBLE_EQ(e->sats[0].sig[0].pr_m, 24767686.375);  // C1 wins L1 over nothing else
  EXPECT_DOUBLE_EQ(e->sats[0].sig[0].cp_cyc, 55923622.160);
  EXPECT_EQ(e->sats[0].sig[0].code.attr, 'C');
  EXPECT_DOUBLE_EQ(e->sats[0].sig[1].pr_m, 24767684.822);  // P2 -> 2W
  EXPECT_EQ(e->sats[0].sig[1].code.attr, 'W');
  EXPECT_EQ(e->sats[0].sig[1].lli, 4);  // L2 "43647388.2424": LLI 4 = tracked under anti-spoofing
  int n = 1;
  while (r.next(e.get(), &err)) ++n;
  EXPECT_FALSE(err.set);
  EXPECT_EQ(n, 120);
}

TEST(RinexNav, Geonet210AndOrbitSanity) {
  NavData nav;
  ParseError err;
  ASSERT_TRUE(read_rinex_nav(test::bundled_data("rtklib-test-rinex/07590920.05n"), &nav, &err)) << err.to_string();
  nav.finalize();
  ASSERT_GT(nav.eph.size(), 20u);
  EXPECT_TRUE(nav.ion_gps.valid());
  for (const KeplerEphemeris& e : nav.eph) {
    const OrbitClock oc = kepler_position(e.toe, e);
    ASSERT_TRUE(oc.ok);
    EXPECT_NEAR(oc.pos_ecef_m.norm(), 26.56e6, 0.6e6);  // GPS orbit radius, e <= 0.02
    EXPECT_LT(std::fabs(oc.clock_s), 1e-3);
  }
}

struct BadCase {
  const char* name;
  const char* text;
  const char* field_or_message;  // must appear in the error
};

TEST(RinexObs, MalformedInputsNameLineAndField) {
  const std::string good = slurp(test::bundled_data("rtklib-test-rinex/07590920.05o"));
  const std::size_t hdr_end = good.find("END OF HEADER");
  const std::string header = good.substr(0, good.find('\n', hdr_end) + 1);
  std::string nan_field = good;
  nan_field.replace(nan_field.find("24767686.375"), 12, "     nan    ");
  std::string bad_version = good;
  bad_version.replace(0, 9, "     9.99");
  std::string truncated = good.substr(0, good.find('\n', hdr_end + 200) + 1);
  const std::string no_end = header.substr(0, header.rfind('\n', header.size() - 2) + 1);
  const BadCase cases[] = {
      {"empty", "", "empty file"},
      {"header-only", header.c_str(), ""},
      {"nan", nan_field.c_str(), "unreadable value"},
      {"version", bad_version.c_str(), "RINEX VERSION"},
      {"truncated", truncated.c_str(), "ends inside"},
      {"garbage", "hello world\n", "RINEX VERSION / TYPE"},
      {"no-end", no_end.c_str(), "END OF HEADER"},
  };
  for (const BadCase& c : cases) {
    RinexObsReader r;
    ParseError err;
    bool ok = r.open_text(c.text, c.name, &err);
    if (ok) {
      auto e = std::make_unique<ObsEpoch>();
      int n = 0;
      while (r.next(e.get(), &err)) ++n;
      if (std::string(c.name) == "header-only") {
        EXPECT_EQ(n, 0);
        EXPECT_FALSE(err.set);  // a header-only file is valid but empty; the CLI reports it
        continue;
      }
    }
    ASSERT_TRUE(err.set) << c.name;
    EXPECT_NE(err.to_string().find(c.field_or_message), std::string::npos) << c.name << ": " << err.to_string();
    EXPECT_EQ(err.file, c.name);
  }
}

TEST(RinexNav, MalformedInputs) {
  const std::string good = slurp(test::bundled_data("rtklib-test-rinex/07590920.05n"));
  std::string nan_field = good;
  const std::size_t p = nan_field.find("D-", nan_field.find("END OF HEADER") + 100);
  nan_field.replace(p - 6, 6, "nan   ");
  const std::string truncated = good.substr(0, good.find('\n', good.find("END OF HEADER") + 250) + 1);
  const BadCase cases[] = {
      {"empty", "", "empty file"},
      {"nan", nan_field.c_str(), "unreadable number"},
      {"truncated", truncated.c_str(), "truncated"},
      {"obs-as-nav", "     2.10           OBSERVATION DATA    G (GPS)             RINEX VERSION / TYPE\n", "not a navigation file"},
  };
  for (const BadCase& c : cases) {
    NavData nav;
    ParseError err;
    EXPECT_FALSE(parse_rinex_nav(c.text, c.name, &nav, &err)) << c.name;
    EXPECT_NE(err.to_string().find(c.field_or_message), std::string::npos) << c.name << ": " << err.to_string();
    if (std::string(c.name) != "empty" && std::string(c.name) != "obs-as-nav") {
      EXPECT_GT(err.line, 0) << c.name;
    }
  }
}

// Integer fields written as floats (IODE, week, health, ...) that no int can
// hold are an error naming the field, not a cast (undefined behaviour: found by
// fuzz_rinex_nav once UBSan stopped the fuzzer).
TEST(RinexNav, IntegerFieldsOutOfRangeNameTheField) {
  const std::string good = slurp(test::bundled_data("rtklib-test-rinex/07590920.05n"));
  const std::size_t body = good.find('\n', good.find("END OF HEADER")) + 1;
  // Line `orbit` (1..7) after the record's first line, field `k` (0..3): RINEX 2 columns 3 + 19 k.
  const auto with_field = [&](int orbit, int k, const char* value19) {
    std::string t = good;
    std::size_t line = body;
    for (int j = 0; j < orbit; ++j) line = t.find('\n', line) + 1;
    t.replace(line + 3 + 19 * static_cast<std::size_t>(k), 19, value19);
    return t;
  };
  struct Case {
    int orbit, k;
    const char* value;
    const char* field;
  };
  const Case cases[] = {
      {1, 0, " 0.100000000000D+21", "IODE"},
      {1, 0, "-0.10000000000D+300", "IODE"},
      {5, 1, " 0.300000000000D+10", "codes on L2"},
      {5, 2, " 0.100000000000D+10", "GPS week"},
      {5, 2, "-0.100000000000D+01", "GPS week"},
      {6, 1, " 0.500000000000D+11", "SV health"},
      {6, 3, "-0.900000000000D+19", "IODC"},
  };
  for (const Case& c : cases) {
    NavData nav;
    ParseError err;
    const std::string text = with_field(c.orbit, c.k, c.value);
    ASSERT_EQ(text.size(), good.size());
    EXPECT_FALSE(parse_rinex_nav(text, "bad.05n", &nav, &err)) << c.field << " = " << c.value;
    EXPECT_NE(err.to_string().find(c.field), std::string::npos) << c.value << ": " << err.to_string();
    EXPECT_NE(err.to_string().find("out of range"), std::string::npos) << err.to_string();
    EXPECT_GT(err.line, 0);
  }
  // The unmodified file still reads (the replacements above hit real fields).
  NavData nav;
  ParseError err;
  EXPECT_TRUE(parse_rinex_nav(good, "good.05n", &nav, &err)) << err.to_string();
}

}  // namespace
}  // namespace skyray::ports
