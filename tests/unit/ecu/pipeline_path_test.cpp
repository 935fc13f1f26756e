// hal/app pieces of the LiDAR-aided ECU path that the firmware/host check
// (tests/tools/firmware_pipeline_check.sh) cannot isolate: pose record codec,
// the bounded pose history against the whole track, rig records, line format.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/map/configured_map_storage.hpp"
#include "hal/app/lidar_aided_engine.hpp"
#include "hal/app/pipeline_line.hpp"
#include "hal/app/pose_history.hpp"
#include "hal/app/pose_record.hpp"
#include "hal/app/static_sizes.hpp"
#include "skyray/config.hpp"

namespace skyray::hal {
namespace {

TEST(PoseRecord, RoundTripsBitsWhateverTheChunking) {
  PoseRecord a;
  a.kind = 'O';
  const double v[8] = {1275188580.1, 0.999999996, -7.22e-7, -2.0723e-5, -8.2891e-5, 0.82913, -0.025842, 0.1 + 0.2};
  for (int i = 0; i < 8; ++i) a.v[i] = v[i];
  std::uint8_t bytes[2 * kPoseRecordBytes];
  encode_pose_record(a, bytes);
  encode_pose_record(a, bytes + kPoseRecordBytes);
  bytes[kPoseRecordBytes] = 'X';  // the second record loses its magic
  PoseRecordDecoder dec;
  int got = 0;
  for (std::size_t i = 0; i < sizeof bytes; ++i) {  // one byte at a time
    PoseRecord r;
    bool ready = false;
    EXPECT_EQ(dec.consume(bytes + i, 1, &r, &ready), 1u);
    if (!ready) continue;
    ++got;
    EXPECT_EQ(r.kind, 'O');
    for (int k = 0; k < 8; ++k) EXPECT_EQ(std::memcmp(&r.v[k], &a.v[k], sizeof(double)), 0) << k;
  }
  EXPECT_EQ(got, 1);
  EXPECT_EQ(dec.stats().records, 1u);
  EXPECT_EQ(dec.stats().bad_magic, 1u);
}

TEST(PoseRecord, ConsumeStopsAfterOneRecord) {
  PoseRecord a;
  a.kind = 'O';
  std::uint8_t bytes[2 * kPoseRecordBytes];
  encode_pose_record(a, bytes);
  encode_pose_record(a, bytes + kPoseRecordBytes);
  PoseRecordDecoder dec;
  PoseRecord r;
  bool ready = false;
  EXPECT_EQ(dec.consume(bytes, sizeof bytes, &r, &ready), kPoseRecordBytes);
  EXPECT_TRUE(ready);
}

TimedPose pose_at(double t) {
  TimedPose p;
  p.t_s = t;
  p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * t, Eigen::Vector3d::UnitZ()));
  p.t_m = Eigen::Vector3d(8.0 * t, 0.3 * t * t, 0.0);
  return p;
}

TEST(PoseHistory, SlidingHistoryInterpolatesLikeTheWholeTrack) {
  PoseHistory<16> h;
  std::vector<TimedPose> all;
  std::size_t hint = 1;
  int slid_checks = 0;
  for (int i = 0; i < 200; ++i) {
    const TimedPose p = pose_at(0.1 * i);
    all.push_back(p);
    ASSERT_TRUE(h.push(p));
    if (i < 3) continue;
    const double t = 0.1 * i - 0.15;  // between the two samples before the newest
    const InterpolatedPose whole = interpolate_pose(Span<const TimedPose>(all.data(), all.size()), t);
    const InterpolatedPose kept = interpolate_pose(h.span(), t, &hint);
    EXPECT_EQ(kept.status, Status::kOk);
    EXPECT_EQ(kept.t_m, whole.t_m) << i;
    EXPECT_EQ(kept.q.coeffs(), whole.q.coeffs()) << i;
    EXPECT_EQ(kept.extrapolated_s, 0.0);
    slid_checks += h.slides() > 0;
  }
  EXPECT_GT(h.slides(), 10u);
  EXPECT_GT(slid_checks, 150);
  EXPECT_LE(h.size(), 16u);
  EXPECT_GE(h.size(), 8u);
}

TEST(PoseHistory, RefusesSamplesNotAfterTheNewest) {
  PoseHistory<8> h;
  EXPECT_TRUE(h.push(pose_at(1.0)));
  EXPECT_FALSE(h.push(pose_at(1.0)));
  EXPECT_FALSE(h.push(pose_at(0.5)));
  EXPECT_TRUE(h.push(pose_at(1.1)));
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h.out_of_order(), 2u);
}

TEST(RigRecord, AppliesExtrinsicsAndRefusesABadQuaternion) {
  LidarAidedConfig c;
  PoseRecord r;
  r.kind = 'R';
  const double v[8] = {0.999739267, 0.006751160, 0.013209112, 0.017359118, 0.45, -0.12, 1.55, 0};
  for (int i = 0; i < 8; ++i) r.v[i] = v[i];
  ASSERT_EQ(apply_rig_record(r, &c), Status::kOk);
  EXPECT_EQ(c.lidar_in_body_m, Eigen::Vector3d(0.45, -0.12, 1.55));
  EXPECT_EQ(c.q_body_lidar.w(), 0.999739267);
  PoseRecord a;
  a.kind = 'A';
  a.v[0] = -0.35, a.v[1] = 0.2, a.v[2] = 1.4;
  ASSERT_EQ(apply_rig_record(a, &c), Status::kOk);
  EXPECT_EQ(c.antenna_in_body_m, Eigen::Vector3d(-0.35, 0.2, 1.4));
  r.v[0] = 2.0;  // |q| = 2.2: not a rotation
  EXPECT_EQ(apply_rig_record(r, &c), Status::kInvalidArgument);
  PoseRecord o;
  o.kind = 'O';
  EXPECT_EQ(apply_rig_record(o, &c), Status::kInvalidArgument);
}

TEST(PipelineLine, ClassesLineAndMethodPrefix) {
  ObsEpoch ep;
  ep.time = GnssTime::from_seconds(1275188583.0);
  EpochOutput out;
  out.n = 25;
  out.n_nlos = 5;
  out.n_corrected = 2;
  char line[kPipelineLineMax];
  ASSERT_GT(format_classes_line(ep, out, line, sizeof line), 0u);
  EXPECT_STREQ(line, "classes,1275188583.000,25,5,2\n");
  ASSERT_GT(format_method_line(ep, out, Method::kCrWls, line, sizeof line), 0u);
  EXPECT_EQ(std::strncmp(line, "cr-wls,1275188583.000,", 22), 0) << line;
  EXPECT_EQ(format_classes_line(ep, out, line, 10), 0u);  // does not fit
}

// Every capacity comes from the generated configuration header, and the
// LiDAR-aided static objects of this build's configuration fit its budget
// (docs/embedded.md: vlp16-small <= 16 MiB, hdl32-full <= 110 MiB).
TEST(NamedConfiguration, CapacitiesComeFromTheHeaderAndFitTheBudget) {
  EXPECT_EQ(kMaxObsPerEpoch, config::kMaxObsPerEpoch);
  EXPECT_EQ(kEngineEphemerisCapacity, config::kEphemerisCapacity);
  EXPECT_EQ(MapParams().voxel_size_m, config::kVoxelSizeM);
  EXPECT_EQ(sizeof(FirmwareUartRing), sizeof(ByteRing<config::kUbxRingBytes>));
  using Map = ConfiguredMapStorage;
  EXPECT_EQ(sizeof(Map::frames) / sizeof(FrameRecord), config::kWindowFrames);
  EXPECT_EQ(sizeof(Map::voxels) / sizeof(FrameVoxel), std::size_t{config::kWindowFrames} * config::kVoxelsPerFrame);
  EXPECT_EQ(sizeof(Map::group_entries) / sizeof(ScratchEntry), config::kVoxelsPerFrame);  // one per kept voxel
  EXPECT_EQ(sizeof(Map::slots) / sizeof(VoxelSlot), config::kGridSlots);
  EXPECT_EQ(sizeof(Map::brick_slots) / sizeof(BrickSlot), config::kBrickSlots);
  std::size_t total = 0;
  for (const StaticSize& st : pipeline_static_sizes<config::kRevolutionPoints>())
    if (st.in_arena) total += st.bytes;
  const std::string name = config::kName;
  ASSERT_TRUE(name == "vlp16-small" || name == "hdl32-full") << name;
  const std::size_t budget_mib = name == "vlp16-small" ? 16 : 110;
  EXPECT_LE(total, budget_mib * 1024 * 1024) << name << ": " << total << " bytes";
  EXPECT_GT(total, budget_mib * 1024 * 1024 / 2) << "the configuration no longer sizes the map?";
}

}  // namespace
}  // namespace skyray::hal
