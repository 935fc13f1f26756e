// The per-epoch line shared by the firmware and ubx_replay, against hand-written text.
#include <gtest/gtest.h>

#include <string>

#include "hal/app/position_line.hpp"

namespace skyray::hal {
namespace {

TEST(PositionLine, SolvedEpochHasRoundedMetresAndIeeeBits) {
  SppSolution sol;
  sol.converged = true;
  sol.pos_ecef_m = Eigen::Vector3d(-3976219.22444, 1.0, -0.00004);
  PositionReport r;
  r.epoch_time.sec = 796435200;  // 2005-04-02 00:00:00 GPST = week 1316 * 604800 + 518400 s
  r.epoch_time.frac = 0.9996;    // rounds up into the next second
  r.status = Status::kOk;
  r.solution = &sol;
  char buf[kPositionLineMax];
  const std::size_t n = format_position_line(r, buf, sizeof buf);
  // Bits from Python struct.pack(">d"); 1.0 = 0x3ff0000000000000; -0.00004 rounds to -0.0000 -> printed as 0.0000 (no sign on zero).
  const std::string want =
      "796435201.000,-3976219.2244,1.0000,0.0000,ok,c14e560d9cba732e,3ff0000000000000,bf04f8b588e368f1\n";
  EXPECT_EQ(std::string(buf), want);
  EXPECT_EQ(n, want.size());
}

TEST(PositionLine, UnsolvedEpochPrintsZerosAndTheReason) {
  PositionReport r;
  r.epoch_time.sec = 12;
  r.status = Status::kTooFewSatellites;
  char buf[kPositionLineMax];
  format_position_line(r, buf, sizeof buf);
  EXPECT_EQ(std::string(buf),
            "12.000,0.0000,0.0000,0.0000,too-few-satellites,0000000000000000,0000000000000000,0000000000000000\n");
}

TEST(PositionLine, TooSmallBufferGivesEmptyString) {
  PositionReport r;
  char buf[10];
  EXPECT_EQ(format_position_line(r, buf, sizeof buf), 0u);
  EXPECT_EQ(buf[0], '\0');
}

}  // namespace
}  // namespace skyray::hal

namespace skyray::hal {
namespace {

TEST(SystemLetters, ParsesRinexLettersAndRejectsOthers) {
  SystemMask m = 0;
  ASSERT_EQ(parse_system_letters("G,C", &m), Status::kOk);
  EXPECT_EQ(m, static_cast<SystemMask>(system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kBeidou)));
  ASSERT_EQ(parse_system_letters("E", &m), Status::kOk);
  EXPECT_EQ(m, system_bit(GnssSystem::kGalileo));
  EXPECT_EQ(parse_system_letters("G,X", &m), Status::kInvalidArgument);
  EXPECT_EQ(m, system_bit(GnssSystem::kGalileo));  // unchanged on error
  EXPECT_EQ(parse_system_letters(",", &m), Status::kInvalidArgument);
}

}  // namespace
}  // namespace skyray::hal
