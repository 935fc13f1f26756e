// Dataset readers (PCD ascii/binary, KITTI .bin, frames/attitude/TUM/nlos CSV)
// and the pipeline YAML, against hand-written files.
#include <gtest/gtest.h>

#include <cmath>

#include "core/map/map_storage.hpp"
#include "core/pipeline/nlos_pipeline.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include "ports/lidar_io/pipeline_config.hpp"
#include "ports/lidar_io/point_file_reader.hpp"
#include "ports/lidar_io/sensor_track_readers.hpp"

namespace skyray::ports {
namespace {

std::string temp_path(const std::string& name) {
  return "/tmp/skyray_pipe_test_" + std::to_string(getpid()) + "_" + name;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string p = temp_path(name);
  std::ofstream f(p, std::ios::binary);
  f << bytes;
  return p;
}

void put_f32(std::string* b, float v) {
  unsigned char c[4];
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int k = 0; k < 4; ++k) c[k] = static_cast<unsigned char>((u >> (8 * k)) & 0xFF);
  b->append(reinterpret_cast<const char*>(c), 4);
}

TEST(PcdReader, AsciiWithExtraFieldsAndCount) {
  const std::string text =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity x y z rgb\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 2 1 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
      "9 9 1.5 -2.25 3.0 0\n8 8 -0.5 0.125 10 0\n";
  std::vector<LidarPoint> pts;
  ParseError err;
  ASSERT_TRUE(parse_pcd(text, "a.pcd", &pts, &err)) << err.to_string();
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_FLOAT_EQ(pts[0].x_m, 1.5f);
  EXPECT_FLOAT_EQ(pts[0].y_m, -2.25f);
  EXPECT_FLOAT_EQ(pts[1].z_m, 10.0f);
}

TEST(PcdReader, BinaryWithRingAndTime) {
  std::string b = "VERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\nTYPE F F F F U F\n"
                  "COUNT 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    put_f32(&b, 1.0f + static_cast<float>(i));
    put_f32(&b, -3.5f);
    put_f32(&b, 0.25f * static_cast<float>(i));
    put_f32(&b, 7.0f);
    b.append("\x05\x00", 2);
    put_f32(&b, 0.01f);
  }
  std::vector<LidarPoint> pts;
  ParseError err;
  ASSERT_TRUE(parse_pcd(b, "b.pcd", &pts, &err)) << err.to_string();
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_FLOAT_EQ(pts[1].x_m, 2.0f);
  EXPECT_FLOAT_EQ(pts[1].y_m, -3.5f);
  EXPECT_FLOAT_EQ(pts[1].z_m, 0.25f);
  // Truncated payload: refused, never read past the buffer.
  ASSERT_FALSE(parse_pcd(b.substr(0, b.size() - 3), "c.pcd", &pts, &err));
  EXPECT_EQ(err.field, "DATA");
}

// read_pcd reads a regular file in one go by its size; a pipe, whose size is
// unknown, through the stream; a file far larger than any frame is refused
// without allocating it. The same points from the file and from the pipe.
TEST(PcdReader, FileAndPipeGiveTheSamePointsAndAHugeFileIsRefused) {
  std::string b = "VERSION 0.7\nFIELDS x y z time\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                  "WIDTH 3000\nHEIGHT 1\nPOINTS 3000\nDATA binary\n";
  for (int i = 0; i < 3000; ++i) {
    put_f32(&b, 0.5f * static_cast<float>(i));
    put_f32(&b, -1.0f * static_cast<float>(i % 7));
    put_f32(&b, 0.25f);
    put_f32(&b, 1e-5f * static_cast<float>(i));
  }
  const std::string file = write_file("pcd_file.pcd", b);
  std::vector<LidarPoint> from_file, from_pipe;
  std::vector<float> t_file, t_pipe;
  ParseError err;
  ASSERT_TRUE(read_pcd(file, &from_file, &err, &t_file)) << err.to_string();
  ASSERT_EQ(from_file.size(), 3000u);
  ASSERT_EQ(t_file.size(), 3000u);
  EXPECT_FLOAT_EQ(from_file[2999].x_m, 1499.5f);
  EXPECT_FLOAT_EQ(t_file[2999], 1e-5f * 2999.0f);

  const std::string fifo = temp_path("pcd_fifo.pcd");
  std::remove(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::ofstream w(fifo, std::ios::binary);  // blocks until the reader opens it
    w << b;
  });
  const bool ok = read_pcd(fifo, &from_pipe, &err, &t_pipe);
  writer.join();
  std::remove(fifo.c_str());
  ASSERT_TRUE(ok) << err.to_string();
  ASSERT_EQ(from_pipe.size(), from_file.size());
  for (std::size_t i = 0; i < from_file.size(); ++i) {
    ASSERT_EQ(from_pipe[i].x_m, from_file[i].x_m);
    ASSERT_EQ(from_pipe[i].y_m, from_file[i].y_m);
    ASSERT_EQ(from_pipe[i].z_m, from_file[i].z_m);
    ASSERT_EQ(t_pipe[i], t_file[i]);
  }

  // 1 GiB + 1 byte, sparse (no disk used): a clear error, nothing allocated.
  const std::string huge = temp_path("huge.pcd");
  {
    std::ofstream h(huge, std::ios::binary);
  }
  ASSERT_EQ(truncate(huge.c_str(), (off_t{1} << 30) + 1), 0);
  EXPECT_FALSE(read_pcd(huge, &from_pipe, &err));
  EXPECT_NE(err.message.find("1 GiB"), std::string::npos) << err.message;
  std::remove(huge.c_str());
  std::remove(file.c_str());
}

TEST(PcdReader, CompressedIsRefusedWithAMessage) {
  const std::string text = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA binary_compressed\n";
  std::vector<LidarPoint> pts;
  ParseError err;
  EXPECT_FALSE(parse_pcd(text, "d.pcd", &pts, &err));
  EXPECT_NE(err.message.find("binary_compressed"), std::string::npos);
}

TEST(KittiReader, Quadruples) {
  std::string b;
  for (float v : {1.0f, 2.0f, 3.0f, 0.5f, -4.0f, 5.5f, -6.0f, 0.0f}) put_f32(&b, v);
  const std::string p = write_file("k.bin", b);
  std::vector<LidarPoint> pts;
  ParseError err;
  ASSERT_TRUE(read_point_file(p, &pts, &err)) << err.to_string();
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_FLOAT_EQ(pts[1].x_m, -4.0f);
  EXPECT_FLOAT_EQ(pts[1].z_m, -6.0f);
  const std::string bad = write_file("bad.bin", b.substr(0, 20));
  EXPECT_FALSE(read_point_file(bad, &pts, &err));
  std::remove(p.c_str());
  std::remove(bad.c_str());
}

TEST(TrackReaders, FramesAttitudeTumAndNlos) {
  ParseError err;
  const std::string frames = write_file("frames.csv", "t,file\n100.0,frames/0.pcd\n100.1,/abs/1.bin\n");
  std::vector<FrameEntry> fe;
  ASSERT_TRUE(read_frames_csv(frames, &fe, &err)) << err.to_string();
  ASSERT_EQ(fe.size(), 2u);
  EXPECT_EQ(fe[0].path, "/tmp/frames/0.pcd");
  EXPECT_EQ(fe[1].path, "/abs/1.bin");

  const std::string att = write_file("att.csv", "t,qw,qx,qy,qz\n1.0,0.7071067811865476,0,0,0.7071067811865476\n");
  std::vector<TimedPose> a;
  ASSERT_TRUE(read_attitude_csv(att, &a, &err)) << err.to_string();
  // 90 deg yaw: body x -> ENU north.
  const Eigen::Vector3d north = a[0].q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(north.y(), 1.0, 1e-12);

  const std::string tum = write_file("p.tum", "# c\n5.0 1 2 3 0 0 0 1\n5.1 1.5 2 3 0 0 1 0\n");
  std::vector<TimedPose> p;
  ASSERT_TRUE(read_poses_tum(tum, &p, &err)) << err.to_string();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].t_m.x(), 1.5);
  EXPECT_NEAR(std::abs(p[1].q.z()), 1.0, 1e-12);

  const std::string back = write_file("back.tum", "5.0 1 2 3 0 0 0 1\n4.0 1 2 3 0 0 0 1\n");
  err = ParseError();
  EXPECT_FALSE(read_poses_tum(back, &p, &err));
  EXPECT_EQ(err.line, 2);
  EXPECT_EQ(err.field, "t");

  const std::string nlos =
      write_file("nlos.csv", "t,sat,los,delay_m,kind,block_height_m\n10.0,G05,0,23.5,reflected,4.0\n10.0,C12,1,0.000,los,\n");
  std::vector<NlosTruthRow> n;
  ASSERT_TRUE(read_nlos_csv(nlos, &n, &err)) << err.to_string();
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0].sat.sys, GnssSystem::kGps);  // sorted: GPS before BDS
  EXPECT_EQ(n[0].los, 0);
  EXPECT_EQ(n[0].delay_m, 23.5);
  EXPECT_EQ(n[0].kind, "reflected");
  const std::string bad = write_file("bad_nlos.csv", "t,sat,los,delay_m\n10.0,X99,0,1\n");
  err = ParseError();
  EXPECT_FALSE(read_nlos_csv(bad, &n, &err));
  EXPECT_EQ(err.field, "sat");
  for (const auto& f : {frames, att, tum, back, nlos, bad}) std::remove(f.c_str());
}

TEST(PipelineConfig, RejectedParamsNameTheirField) {
  PipelineParams p = PipelineParams::skyray_mode();
  EXPECT_EQ(pipeline_params_problem(p), nullptr);
  EXPECT_EQ(pipeline_params_problem(PipelineParams::paper_mode()), nullptr);
  p.k_w = 0.0;
  ASSERT_NE(pipeline_params_problem(p), nullptr);
  EXPECT_EQ(std::string(pipeline_params_problem(p)).rfind("k_w", 0), 0u);
  p = PipelineParams::skyray_mode();
  p.map.step_m = -1.0;  // a YAML value the parser passes on: init names it
  ASSERT_NE(pipeline_params_problem(p), nullptr);
  EXPECT_EQ(std::string(pipeline_params_problem(p)).rfind("map.step_m", 0), 0u);
  p = PipelineParams::skyray_mode();
  p.nlos_clear_residual_m = -1.0;
  ASSERT_NE(pipeline_params_problem(p), nullptr);
  EXPECT_EQ(std::string(pipeline_params_problem(p)).rfind("nlos_clear_residual_m", 0), 0u);
  p = PipelineParams::skyray_mode();
  p.nlos_clear_min_freedom = 0.0;
  ASSERT_NE(pipeline_params_problem(p), nullptr);
  EXPECT_EQ(std::string(pipeline_params_problem(p)).rfind("nlos_clear_min_freedom", 0), 0u);
  p = PipelineParams::skyray_mode();
  p.los_residual_limit_m = std::nan("");
  ASSERT_NE(pipeline_params_problem(p), nullptr);
  EXPECT_EQ(std::string(pipeline_params_problem(p)).rfind("los_residual_limit_m", 0), 0u);
  // LOS_DEFAULT counts march steps: the local-top exit must come after them.
  p = PipelineParams::skyray_mode();
  p.los_default_max_steps = p.map.local_top_exit_min_steps;
  ASSERT_NE(pipeline_params_problem(p), nullptr);
  EXPECT_EQ(std::string(pipeline_params_problem(p)).rfind("los_default_max_steps", 0), 0u);
}

TEST(PipelineConfig, ModeOverridesAndUnknownKeys) {
  PipelineParams p = PipelineParams::skyray_mode();
  MapCapacity cap;
  ParseError err;
  ASSERT_TRUE(parse_pipeline_config("mode: paper\nk_w: 0.5\nmap: {step_m: 0.25}\ncapacity: {frames: 20}\n", "p.yaml",
                                    &p, &cap, &err))
      << err.to_string();
  EXPECT_EQ(p.mode, PipelineMode::kPaper);
  EXPECT_FALSE(p.map.carving);
  EXPECT_EQ(p.k_w, 0.5);
  EXPECT_EQ(p.map.step_m, 0.25);
  EXPECT_EQ(cap.frames, 20u);
  ASSERT_TRUE(parse_pipeline_config("nlos_clear_residual_m: 4\nnlos_clear_min_los: 7\nnlos_clear_min_freedom: 0.5\n",
                                    "c.yaml", &p, &cap, &err))
      << err.to_string();
  EXPECT_EQ(p.nlos_clear_residual_m, 4.0);
  EXPECT_EQ(p.nlos_clear_min_los, 7u);
  EXPECT_EQ(p.nlos_clear_min_freedom, 0.5);
  EXPECT_TRUE(p.map.motion_compensation);  // paper mode too: input conditioning, not a rule of the method
  ASSERT_TRUE(parse_pipeline_config("map: {motion_compensation: false, max_point_time_s: 0.2}\n", "m.yaml", &p, &cap,
                                    &err))
      << err.to_string();
  EXPECT_FALSE(p.map.motion_compensation);
  EXPECT_EQ(p.map.max_point_time_s, 0.2);
  EXPECT_EQ(p.map.deskew_hold_error_m, 0.002);  // the default
  ASSERT_TRUE(parse_pipeline_config("map: {deskew_hold_error_m: 0}\n", "h.yaml", &p, &cap, &err)) << err.to_string();
  EXPECT_EQ(p.map.deskew_hold_error_m, 0.0);
  EXPECT_TRUE(p.map.unobserved_requires_grounded_column);
  ASSERT_TRUE(parse_pipeline_config(
      "map: {unobserved_requires_grounded_column: false, grounded_column_foot_m: 2.5, grounded_column_max_gap_voxels: 6}\n",
      "g.yaml", &p, &cap, &err))
      << err.to_string();
  EXPECT_FALSE(p.map.unobserved_requires_grounded_column);
  EXPECT_EQ(p.map.grounded_column_foot_m, 2.5);
  EXPECT_EQ(p.map.grounded_column_max_gap_voxels, 6u);
  ASSERT_TRUE(parse_pipeline_config("map: {grounded_column_min_travel_m: 0, grounded_column_travel_frames: 20}\n",
                                    "s.yaml", &p, &cap, &err))
      << err.to_string();
  EXPECT_EQ(p.map.grounded_column_min_travel_m, 0.0);
  EXPECT_EQ(p.map.grounded_column_travel_frames, 20u);
  ASSERT_TRUE(parse_pipeline_config("map: {grounded_column_max_gap_voxels: 65}\n", "h.yaml", &p, &cap, &err));
  ASSERT_NE(map_params_problem(p.map), nullptr);
  EXPECT_NE(std::string(map_params_problem(p.map)).find("grounded_column_max_gap_voxels"), std::string::npos);
  p.map.grounded_column_max_gap_voxels = 4;
  ASSERT_TRUE(parse_pipeline_config("map: {specular_tolerance_deg: 7.5, specular_min_points: 9}\n", "c.yaml", &p, &cap,
                                    &err))
      << err.to_string();
  EXPECT_EQ(p.map.specular_tolerance_deg, 7.5);
  EXPECT_EQ(p.map.specular_min_points, 9u);
  EXPECT_EQ(map_params_problem(p.map), nullptr);
  ASSERT_TRUE(parse_pipeline_config("map: {specular_tolerance_deg: .nan}\n", "n.yaml", &p, &cap, &err));
  ASSERT_NE(map_params_problem(p.map), nullptr);  // NaN would silently reject every reflector
  EXPECT_NE(std::string(map_params_problem(p.map)).find("specular_tolerance_deg"), std::string::npos);
  p.map.specular_tolerance_deg = 5.0;
  // (d): the extended walls and their weight and gate.
  EXPECT_TRUE(PipelineParams::skyray_mode().map.reflector_extends_walls);
  EXPECT_FALSE(PipelineParams::paper_mode().map.reflector_extends_walls);
  ASSERT_TRUE(parse_pipeline_config("extended_wall_weight: 0.3\nextended_wall_min_usable: 10\nextended_wall_min_los: 6\n"
                                    "map: {reflector_extends_walls: false, extended_wall_max_tilt_deg: 15, "
                                    "extended_wall_depth_voxels: 60}\n",
                                    "x.yaml", &p, &cap, &err))
      << err.to_string();
  EXPECT_EQ(p.extended_wall_weight, 0.3);
  EXPECT_EQ(p.extended_wall_min_usable, 10);
  EXPECT_EQ(p.extended_wall_min_los, 6);
  EXPECT_FALSE(p.map.reflector_extends_walls);
  EXPECT_EQ(p.map.extended_wall_max_tilt_deg, 15.0);
  EXPECT_EQ(p.map.extended_wall_depth_voxels, 60u);
  EXPECT_EQ(pipeline_params_problem(p), nullptr);
  EXPECT_FALSE(parse_pipeline_config("extended_wall_weight: 0\n", "w.yaml", &p, &cap, &err));
  EXPECT_EQ(err.field, "extended_wall_weight");
  err = ParseError();
  p.extended_wall_weight = 0.1;
  for (const char* bad : {"map: {extended_wall_depth_voxels: 0}\n", "map: {extended_wall_depth_voxels: 100000}\n",
                          "map: {unobserved_column_depth: 4000000000}\n", "map: {extended_wall_max_tilt_deg: .nan}\n"}) {
    PipelineParams q = PipelineParams::skyray_mode();
    ASSERT_TRUE(parse_pipeline_config(bad, "d.yaml", &q, &cap, &err)) << bad << err.to_string();
    EXPECT_NE(map_params_problem(q.map), nullptr) << bad;  // a column walk bounded, a NaN tilt never silently on
    EXPECT_NE(pipeline_params_problem(q), nullptr) << bad;
  }
  // No correction without a spare measurement (skyray), the paper's rules without the gate.
  EXPECT_EQ(PipelineParams::skyray_mode().correction_min_redundancy, 1);
  EXPECT_EQ(PipelineParams::paper_mode().correction_min_redundancy, 0);
  // The two correction gates: a value in range is taken, one past either end names the key.
  struct Gate {
    const char* key;
    int max;
    int PipelineParams::*field;
  };
  for (const Gate g : {Gate{"correction_min_redundancy", 20, &PipelineParams::correction_min_redundancy},
                       Gate{"correction_min_usable", 64, &PipelineParams::correction_min_usable}}) {
    const std::string key = g.key;
    ASSERT_TRUE(parse_pipeline_config(key + ": 3\n", "r.yaml", &p, &cap, &err)) << key << err.to_string();
    EXPECT_EQ(p.*g.field, 3) << key;
    for (const int bad : {-1, g.max + 1}) {
      err = ParseError();
      EXPECT_FALSE(parse_pipeline_config(key + ": " + std::to_string(bad) + "\n", "r.yaml", &p, &cap, &err)) << key;
      EXPECT_EQ(err.field, key) << bad;
    }
  }
  err = ParseError();
  ASSERT_TRUE(parse_pipeline_config("map: {max_point_time_s: 2}\n", "t.yaml", &p, &cap, &err));
  ASSERT_NE(map_params_problem(p.map), nullptr);  // what skyray run reports before it starts
  EXPECT_NE(std::string(map_params_problem(p.map)).find("max_point_time_s"), std::string::npos);
  err = ParseError();
  ASSERT_TRUE(parse_pipeline_config("map: {max_point_time_s: 0.25, deskew_hold_error_m: 0.5}\n", "h.yaml", &p, &cap,
                                    &err));
  ASSERT_NE(map_params_problem(p.map), nullptr);
  EXPECT_NE(std::string(map_params_problem(p.map)).find("deskew_hold_error_m"), std::string::npos);
  err = ParseError();
  EXPECT_FALSE(parse_pipeline_config("map: {stepm: 1}\n", "q.yaml", &p, &cap, &err));
  EXPECT_EQ(err.field, "map.stepm");
  EXPECT_EQ(err.line, 1);
  err = ParseError();
  EXPECT_FALSE(parse_pipeline_config("k_w: 2\n", "r.yaml", &p, &cap, &err));
  EXPECT_EQ(err.field, "k_w");
}

TEST(PipelineConfig, VoxelSlotFollowsTheFrameSizeUnlessGiven) {
  PipelineParams p = PipelineParams::skyray_mode();
  ParseError err;
  MapCapacity cap;
  EXPECT_EQ(cap.voxels_per_frame, config::kVoxelsPerFrame);  // the build's configuration
  // A frame size alone: the voxel slot the storage gives that size by default.
  ASSERT_TRUE(parse_pipeline_config("capacity: {points_per_frame: 100000}\n", "a.yaml", &p, &cap, &err))
      << err.to_string();
  EXPECT_EQ(cap.points_per_frame, 100000u);
  EXPECT_EQ(cap.voxels_per_frame, default_voxels_per_frame(100000));
  EXPECT_EQ(cap.voxels_per_frame, 25000u);
  // Both given: taken as written, in either order.
  cap = MapCapacity();
  ASSERT_TRUE(parse_pipeline_config("capacity: {voxels_per_frame: 9000, points_per_frame: 30000}\n", "b.yaml", &p, &cap,
                                    &err))
      << err.to_string();
  EXPECT_EQ(cap.voxels_per_frame, 9000u);
  EXPECT_EQ(cap.points_per_frame, 30000u);
  // Zero is refused like the other capacities.
  err = ParseError();
  EXPECT_FALSE(parse_pipeline_config("capacity: {voxels_per_frame: 0}\n", "c.yaml", &p, &cap, &err));
  EXPECT_EQ(err.field, "capacity");
}

}  // namespace
}  // namespace skyray::ports
