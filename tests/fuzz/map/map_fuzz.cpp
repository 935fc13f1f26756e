// Fuzz target: the sliding-window map, the ray march and the reflector sweep
// fed hostile sequences (NaN / inf / huge coordinates, non-unit quaternions,
// pose jumps, frames larger than their slot, a grid that fills up) must never
// crash, read out of bounds or hit UB (ASan + UBSan), and must keep their
// books: every input point is accounted for by exactly one counter, the grid
// holds exactly the points the ring holds, evict never misses a voxel.
//
// Input: byte 0 picks the parameters (paper mode, DDA, 3x3x3 stencil, voxel
// size); then a sequence of operations, each an opcode byte and its operands.
// The storage is tiny (4 frames of 96 points and 48 voxel records, 256 grid
// slots, 64 bricks) so truncation (of points and of voxels), the grid's full
// policy and window resets are reached quickly.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>
#ifdef SKYRAY_FUZZ_TRACE  // -DSKYRAY_FUZZ_TRACE: print what each operation did (to check the seeds)
#include <cstdio>
#define TRACE(...) std::fprintf(stderr, __VA_ARGS__)
#else
#define TRACE(...) ((void)0)
#endif

#include "core/map/map_storage.hpp"
#include "core/map/ray_marcher.hpp"
#include "tests/unit/map/march_reference.hpp"
#include "core/map/reflector_search.hpp"

namespace {

using skyray::LidarPoint;

/// Bounded reader over the fuzz input: past the end every read gives zero.
class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool empty() const { return i_ >= n_; }
  std::uint8_t u8() { return i_ < n_ ? d_[i_++] : 0; }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::int16_t i16() { return static_cast<std::int16_t>(static_cast<std::uint16_t>(u8() | (u8() << 8))); }
  /// Any bit pattern: NaN, inf, denormals and 1e38 included.
  float raw_float() {
    std::uint8_t b[4] = {u8(), u8(), u8(), u8()};
    float f;
    std::memcpy(&f, b, 4);
    return f;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_ = 0;
};

/// A coordinate: mostly street-sized (cm resolution, +-327 m), sometimes any float.
double coord_m(Bytes* in, bool raw) { return raw ? double{in->raw_float()} : 0.01 * in->i16(); }

using Storage = skyray::StaticMapStorage<4, 96, 256, false, 64, 48>;
Storage g_storage;  // static: allocated once, re-initialised per input
LidarPoint g_points[200];
float g_times[200];
LidarPoint g_no_return[40];

[[noreturn]] void fail() { __builtin_trap(); }

/// The grid holds exactly the ring's points, each frame's records sum to its
/// point count, and the grid's voxel count is its live slots.
void check_books(const skyray::SlidingWindowMap& map) {
  if (map.stats().inconsistencies != 0) fail();
  std::uint64_t in_ring = 0;
  for (std::uint32_t f = 0; f < map.ring().size(); ++f) {
    std::uint64_t in_records = 0;
    for (const skyray::FrameVoxel& v : map.ring().frame_voxels(f)) {
      if (v.count == 0) fail();
      in_records += v.count;
    }
    if (in_records != map.ring().frame(f).point_count || map.ring().frame_voxels(f).size() > 48) fail();
    in_ring += map.ring().frame(f).point_count;
  }
  std::uint64_t in_grid = 0;
  std::uint32_t live = 0;
  for (const skyray::VoxelSlot& s : map.grid().slots()) {
    if (s.key == skyray::kEmptyVoxelWord) continue;
    ++live;
    if (s.count == 0) fail();  // an empty voxel must have been deleted
    in_grid += s.count;
  }
  if (in_grid != in_ring || live != map.grid().stats().occupied_voxels) fail();
}

void insert(skyray::SlidingWindowMap* map, Bytes* in) {
  const std::uint8_t mode = in->u8();
  const bool raw_points = (mode & 1) != 0, raw_pose = (mode & 2) != 0, timed = (mode & 4) != 0;
  const std::uint32_t n = in->u8() % 200u;   // up to twice the slot: truncation
  const std::uint32_t m = in->u8() % 40u;
  for (std::uint32_t i = 0; i < n; ++i) {
    g_points[i].x_m = static_cast<float>(coord_m(in, raw_points));
    g_points[i].y_m = static_cast<float>(coord_m(in, raw_points));
    g_points[i].z_m = static_cast<float>(coord_m(in, raw_points));
    // Firing times: raw floats (NaN, huge), or -0.1..0.41 s (some past max_point_time_s).
    if (timed) g_times[i] = raw_points ? in->raw_float() : 0.002f * static_cast<float>(in->u8()) - 0.1f;
  }
  for (std::uint32_t i = 0; i < m; ++i) {
    g_no_return[i].x_m = static_cast<float>(coord_m(in, raw_points));
    g_no_return[i].y_m = static_cast<float>(coord_m(in, raw_points));
    g_no_return[i].z_m = static_cast<float>(coord_m(in, raw_points));
  }
  skyray::LidarFrameInput f;
  f.points = skyray::Span<const LidarPoint>(g_points, n);
  f.no_return_dirs = skyray::Span<const LidarPoint>(g_no_return, m);
  if (raw_pose) {
    f.q_map_lidar = Eigen::Quaterniond(in->raw_float(), in->raw_float(), in->raw_float(), in->raw_float());
    f.t_map_lidar_m = Eigen::Vector3d(in->raw_float(), in->raw_float(), in->raw_float());
  } else {
    const double k = 2.0 * 3.14159265358979 / 256.0;
    f.q_map_lidar = Eigen::AngleAxisd(k * in->u8(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(k * in->u8(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(k * in->u8(), Eigen::Vector3d::UnitX());
    f.t_map_lidar_m = Eigen::Vector3d(0.05 * in->i16(), 0.05 * in->i16(), 0.05 * in->i16());
  }
  if (timed) {
    // One time per point, or (mode bit 3) one short: the frame must be refused.
    const std::uint32_t nt = (mode & 8) != 0 && n > 0 ? n - 1 : n;
    f.point_time_s = skyray::Span<const float>(g_times, nt);
    if (raw_pose) {
      f.motion.omega_rad_s = Eigen::Vector3d(in->raw_float(), in->raw_float(), in->raw_float());
      f.motion.velocity_m_s = Eigen::Vector3d(in->raw_float(), in->raw_float(), in->raw_float());
    } else {  // up to 6.4 rad/s and 77 m/s per axis: beyond a road vehicle's bounds too
      f.motion.omega_rad_s = Eigen::Vector3d(0.05 * in->i8(), 0.05 * in->i8(), 0.05 * in->i8());
      f.motion.velocity_m_s = Eigen::Vector3d(0.6 * in->i8(), 0.6 * in->i8(), 0.6 * in->i8());
    }
  }
  const std::uint32_t frames_before = map->ring().size();
  const skyray::InsertReport r = map->insert_frame(f);
  TRACE("insert n=%u status=%d stored=%u nonfinite=%u range=%u ego=%u ground=%u trunc=%u refused=%u reset=%d\n", n,
        static_cast<int>(r.status), r.stored_points, r.nonfinite, r.out_of_range, r.ego, r.ground, r.truncated,
        r.refused_by_grid, r.window_reset ? 1 : 0);
  if (r.input_points != n) fail();
  if (r.status == skyray::Status::kInvalidArgument) {
    if (r.seq != 0 || map->ring().size() != frames_before) fail();  // rejected: nothing changed
    return;
  }
  // Every point ends in exactly one place.
  const std::uint64_t accounted = std::uint64_t{r.stored_points} + r.nonfinite + r.bad_time + r.out_of_range + r.ego +
                                  r.ground + r.downsampled + r.truncated + r.refused_by_grid;
  if (accounted != n) fail();
  // A frame with times is compensated (with a plausible motion) or refused above; never silently rigid.
  if (r.motion_compensated != !f.point_time_s.empty()) fail();
  if (!timed && r.bad_time != 0) fail();
  if ((r.truncated > 0 || r.refused_by_grid > 0) != (r.status == skyray::Status::kCapacityExceeded)) fail();
  if (r.seq == 0 || map->ring().size() == 0 || map->ring().frame(map->ring().size() - 1).point_count != r.stored_points ||
      map->ring().frame_voxels(map->ring().size() - 1).size() != r.stored_voxels)
    fail();
}

/// A direction from two bytes (any azimuth, elevation -90..+90 deg) or any floats.
Eigen::Vector3d direction(Bytes* in, bool raw) {
  if (raw) return Eigen::Vector3d(in->raw_float(), in->raw_float(), in->raw_float());
  const double az = in->u8() * (2.0 * 3.14159265358979 / 256.0);
  const double el = (in->u8() - 128.0) * (3.14159265358979 / 256.0);
  return Eigen::Vector3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
}

void march(const skyray::SlidingWindowMap& map, const skyray::MapParams& prm, Bytes* in) {
  const std::uint8_t mode = in->u8();
  const bool raw = (mode & 1) != 0;
  const Eigen::Vector3d o(coord_m(in, raw), coord_m(in, raw), coord_m(in, raw));
  const Eigen::Vector3d u = direction(in, raw);
  skyray::MapParams q = prm;
  q.march_mode = (mode & 2) != 0 ? skyray::MarchMode::kVoxelDda : skyray::MarchMode::kFixedStep;
  // Rule (b)'s column tests both ways (bits that also set the profile length).
  if ((mode & 0x80) != 0) q.unobserved_requires_grounded_column = !q.unobserved_requires_grounded_column;
  if ((mode & 0x40) != 0) q.unobserved_column_min_view_m = 0.0;
  const skyray::RayMarcher m(map, q);
  std::uint16_t profile[64];
  const std::size_t np = (mode >> 2) % 65u;
  const skyray::MarchResult r = m.march(o, u, skyray::Span<std::uint16_t>(profile, np));
  TRACE("march status=%d outcome=%d d=%.2f count=%u steps=%u\n", static_cast<int>(r.status),
        static_cast<int>(r.outcome), r.distance_m, r.blocking_count, r.steps);
  if (r.status != skyray::Status::kOk) {
    if (r.status != skyray::Status::kInvalidArgument) fail();
    return;
  }
  if (r.outcome != skyray::RayOutcome::kLos && r.outcome != skyray::RayOutcome::kNlos &&
      r.outcome != skyray::RayOutcome::kLikelyBlocked)
    fail();
  if (!(r.distance_m >= 0.0 && r.distance_m <= q.max_distance_m + q.step_m + q.voxel_size_m)) fail();
  if (r.profile_size > np) fail();
  if (r.outcome == skyray::RayOutcome::kNlos &&
      (r.blocking_count <= (q.march_mode == skyray::MarchMode::kVoxelDda ? q.dda_count_threshold : q.count_threshold) ||
       !r.blocking_point_m.allFinite()))
    fail();
  if (q.march_mode != skyray::MarchMode::kFixedStep) return;
  // Differential: the fast fixed-step march (brick nibbles, skips over empty
  // bricks and brick faces, the local-top exit, the column masks of (b)) must
  // answer exactly what Alg. 2 read literally answers (every block voxel of
  // every step from the table). Same direction as march() normalises it.
  const Eigen::Vector3d un = u / u.norm();
  std::vector<std::uint16_t> want_profile;
  const skyray::MarchResult want = skyray::test::reference_fixed(map, q, o, un, &want_profile);
  TRACE("reference outcome=%d d=%.2f count=%u\n", static_cast<int>(want.outcome), want.distance_m, want.blocking_count);
  if (r.outcome != want.outcome || r.distance_m != want.distance_m || r.blocking_count != want.blocking_count ||
      r.left_top != want.left_top)
    fail();
  if (r.outcome == skyray::RayOutcome::kNlos && !((r.blocking_point_m - want.blocking_point_m).norm() <= 1e-6)) fail();
  if (r.profile_size != std::min<std::size_t>(want_profile.size(), np)) fail();
  for (std::size_t k = 0; k < r.profile_size; ++k)
    if (profile[k] != want_profile[k]) fail();
}

void sweep(const skyray::SlidingWindowMap& map, Bytes* in) {
  const std::uint8_t mode = in->u8();
  const bool raw = (mode & 1) != 0;
  const Eigen::Vector3d a(coord_m(in, raw), coord_m(in, raw), coord_m(in, raw));
  const double az = raw ? double{in->raw_float()} : in->u8() * (2.0 * 3.14159265358979 / 256.0);
  const double el = raw ? double{in->raw_float()} : in->u8() * (3.14159265358979 / 512.0);
  Eigen::Matrix3d r_map_enu = Eigen::Matrix3d::Identity();
  if ((mode & 2) != 0) r_map_enu = Eigen::AngleAxisd(in->u8() * 0.0245, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  skyray::ReflectorCandidate cands[8];
  const std::size_t nc = (mode >> 2) % 9u;
  const skyray::RayMarcher m(map);
  const skyray::ReflectorResult r =
      skyray::search_reflector(m, map, a, r_map_enu, az, el, skyray::Span<skyray::ReflectorCandidate>(cands, nc));
  TRACE("sweep status=%d found=%d blocked=%u candidates=%u delay=%.2f\n", static_cast<int>(r.status), r.found ? 1 : 0,
        r.blocked_rays, r.candidates, r.best.delay_m);
  if (r.status != skyray::Status::kOk) {
    if (r.status != skyray::Status::kInvalidArgument || r.found) fail();
    return;
  }
  if (r.candidates_written > nc || r.candidates > r.blocked_rays) fail();
  if (r.found && !(std::isfinite(r.best.delay_m) && r.best.point_m.allFinite() && r.best.distance_m >= 0.0)) fail();
  // Only (d) proposes candidates on extended walls, and the specular rule keeps them only when they mirror.
  const skyray::MapParams& q = map.params();
  if (r.found && r.best.extended_wall && !(q.reflector_extends_walls && (q.reflector_rule != skyray::ReflectorRule::kSpecular || r.best.specular_ok)))
    fail();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t cfg = in.u8();
  skyray::MapParams prm = (cfg & 1) != 0 ? skyray::MapParams::paper() : skyray::MapParams();
  if ((cfg & 2) != 0) prm.march_mode = skyray::MarchMode::kVoxelDda;
  if ((cfg & 4) != 0) prm.neighbourhood = skyray::Neighbourhood::k3x3x3;
  static const double kVoxel[4] = {0.5, 0.25, 1.0, 0.5};
  prm.voxel_size_m = kVoxel[(cfg >> 3) & 3];
  prm.max_distance_m = (cfg & 32) != 0 ? 60.0 : prm.max_distance_m;
  if ((cfg & 64) != 0) {
    // (d): sweeps extend walls into unobserved space (specular rule), marches use
    // the sweep's deep column walk above the window's top (the reference follows).
    prm.reflector_extends_walls = true;
    prm.reflector_rule = skyray::ReflectorRule::kSpecular;
    prm.unobserved_above_map_top = true;
    prm.unobserved_column_depth = prm.extended_wall_depth_voxels;
  }
  skyray::SlidingWindowMap map;
  if (map.init(prm, g_storage.view()) != skyray::Status::kOk) fail();  // every choice above is valid
  // Bounded work per input: at most 24 operations, of which at most 2 sweeps.
  int sweeps = 0;
  for (int op = 0; op < 24 && !in.empty(); ++op) {
    switch (in.u8() % 6u) {
      case 0:
      case 1: insert(&map, &in); break;
      case 2: map.evict_oldest(); break;
      case 3: march(map, prm, &in); break;
      case 4:
        if (sweeps++ < 2) sweep(map, &in);
        break;
      default: map.clear(); break;
    }
    check_books(map);
  }
  return 0;
}
