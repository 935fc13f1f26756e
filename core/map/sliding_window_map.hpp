// SlidingWindowMap (paper section III, Alg. 1): the last N_sw LiDAR frames,
// stored once in the odometry/map frame, and the static hash grid built from
// them incrementally (insert newest, evict oldest; never rebuilt). Queries
// transform the *rays* into the map frame instead of the points (eq. 1-2 are
// applied to one antenna position and one direction per satellite).
//
// Insert pipeline per point (all tests in the LiDAR frame, before the pose):
//   non-finite -> dropped; range outside [min_range, max_range] -> dropped;
//   inside the ego-vehicle box -> dropped; ground (below road plane + band) ->
//   dropped; optional per-frame voxel downsample; then grouped by voxel
//   (truncated at points_per_frame) and counted into the grid. Every drop has
//   its own counter. The window keeps each frame as its voxels (FrameRing:
//   key, count, offset sums), in first-seen order, so evicting it subtracts
//   the records instead of re-voxelising the points.
//
// Ground removal: a height band relative to the vehicle's road plane, which is
// the LiDAR's x-y plane lowered by lidar_height_m. It assumes the LiDAR is
// mounted level on the body (true for the roof mounts of the paper's and
// UrbanNav's rigs); a local-normal test is not done, so kerbs lower than the
// band vanish and a steep ramp ahead survives as "obstacle" (documented in
// docs/map.md).
#pragma once
#include <array>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/frame_scratch.hpp"
#include "core/map/lidar_frame.hpp"
#include "core/map/map_params.hpp"
#include "core/map/frame_ring.hpp"
#include "core/map/mark_queue.hpp"
#include "core/map/recent_key_filter.hpp"
#include "core/map/voxel_grid.hpp"

namespace skyray {

/// Caller-owned memory of a map (see StaticMapStorage for a fixed-size owner).
struct MapStorageView {
  Span<FrameRecord> frames;            ///< N_sw records
  Span<FrameVoxel> voxels;             ///< N_sw * voxels_per_frame
  std::uint32_t voxels_per_frame = 0;  ///< voxel records a frame slot holds
  std::uint32_t points_per_frame = 0;  ///< points of one frame the insert takes
  Span<VoxelSlot> slots;               ///< power of two
  Span<std::uint32_t> bricks;          ///< kBrickCells
  Span<BrickSlot> brick_slots;         ///< power of two (occupied bricks, ~ voxels / 20 in streets)
  /// The insert's grouping table: one entry per distinct voxel of the frame, and
  /// no frame keeps more than voxels_per_frame of them, so that is its size.
  Span<std::uint32_t> group_index;     ///< power of two >= 2 * voxels_per_frame
  Span<ScratchEntry> group_entries;    ///< voxels_per_frame
  Span<std::uint32_t> downsample_index;   ///< power of two >= 2 * points_per_frame; may be empty when downsample_m = 0
  Span<ScratchEntry> downsample_entries;  ///< points_per_frame; may be empty when downsample_m = 0
};

struct InsertReport {
  Status status = Status::kOk;   ///< kOk; kCapacityExceeded = inserted but truncated/refused; else rejected
  std::uint32_t seq = 0;         ///< sequence number given to the frame (0 if rejected)
  std::uint32_t input_points = 0;
  std::uint32_t stored_points = 0;  ///< points the grid took from this frame
  std::uint32_t stored_voxels = 0;  ///< voxel records the frame's slot holds
  std::uint32_t nonfinite = 0;
  std::uint32_t bad_time = 0;  ///< firing time NaN or beyond max_point_time_s (motion-compensated frames)
  std::uint32_t out_of_range = 0;
  std::uint32_t ego = 0;
  std::uint32_t ground = 0;
  std::uint32_t downsampled = 0;
  std::uint32_t truncated = 0;        ///< did not fit the frame slot (points_per_frame, or their voxel beyond voxels_per_frame)
  std::uint32_t refused_by_grid = 0;  ///< grid full policy
  std::uint32_t evicted_frames = 0;
  bool window_reset = false;          ///< pose jumped > max_pose_jump_m: window cleared first
  bool motion_compensated = false;    ///< returns de-skewed with their firing times (else a rigid sweep)
  std::uint32_t carved_beams = 0;
  std::uint64_t carve_voxel_visits = 0;
  std::uint32_t retired_transient = 0;  ///< voxels retired as transient returns (MapParams::transient_removal)
};

struct MapStats {
  std::uint64_t frames_inserted = 0;
  std::uint64_t frames_rejected = 0;
  std::uint64_t frames_truncated = 0;
  std::uint64_t points_truncated = 0;
  std::uint64_t points_refused = 0;
  std::uint64_t window_resets = 0;
  std::uint64_t inconsistencies = 0;  ///< evict found a voxel missing: must stay 0 (tested)
};

/// Why init() would refuse these parameters (the field and its valid range), or nullptr.
const char* map_params_problem(const MapParams& params);

class SlidingWindowMap {
 public:
  Status init(const MapParams& params, const MapStorageView& storage);
  void clear();

  /// Inserts a frame (evicting the oldest when the window is full) and, when
  /// params.carving is on, carves free space with its beams.
  InsertReport insert_frame(const LidarFrameInput& frame);
  /// Drops the oldest frame; false when empty.
  bool evict_oldest();
  /// Carves with the beams of a frame already inserted as sequence seq
  /// (insert_frame calls it; public so a caller can carve a subset of frames).
  void carve_frame(const LidarFrameInput& frame, std::uint32_t seq, InsertReport* report);

  /// The points insert_frame() would keep of this frame after its point
  /// filters (finite, range, ego box, ground), packed as it packs them, in
  /// input order; no downsampling, no truncation beyond out.size(), no grid.
  /// For peers that index the same window differently (the kd-tree
  /// benchmarks) and for tests. Returns the number written; 0 for an unusable pose.
  std::uint32_t filter_points(const LidarFrameInput& frame, Span<PackedPoint> out) const;

  const VoxelGrid& grid() const { return grid_; }
  const FrameRing& ring() const { return ring_; }
  const MapParams& params() const { return params_; }
  const MapStats& stats() const { return stats_; }
  double voxel_size_m() const { return params_.voxel_size_m; }
  /// Where the window's frames stand relative to the map column at (x_m, y_m):
  /// the road under the frame whose sensor is horizontally nearest to it (its
  /// origin lowered by lidar_height_m; map z is up and the mount level, as for
  /// ground removal), and the largest horizontal distance of any frame's sensor.
  /// For rule (b)'s column tests: a local road height, so a slope of a few
  /// percent over the window does not move the foot by metres, and how far the
  /// window looked at the column from. O(N_sw); {-lidar_height_m, 0} when empty.
  struct ColumnView {
    double road_z_m = 0.0;
    double farthest_m = 0.0;
  };
  ColumnView column_view(double x_m, double y_m) const;
  /// Horizontal distance between the newest frame's sensor and that of the frame
  /// `frames` before it (or the oldest in the window); 0 for fewer than 2 frames.
  double recent_travel_m(std::uint32_t frames) const;
  /// Map-frame position of a packed point of frame record f.
  static Eigen::Vector3d unpack(const FrameRecord& f, const PackedPoint& p) {
    return f.origin_m + 0.01 * Eigen::Vector3d(p.x_cm, p.y_cm, p.z_cm);
  }

 private:
  VoxelKey key_of(const Eigen::Vector3d& p_m) const;
  void retire_transient_returns(std::uint32_t seq, InsertReport* report);
  void carve_ego_box(const Eigen::Matrix3d& r_map_lidar, const Eigen::Vector3d& t_m, std::uint32_t seq);
  std::uint64_t carve_beam(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double length_m,
                           std::uint32_t seq);

  MapParams params_;
  double inv_voxel_ = 2.0;
  std::int32_t voxel_cm_ = 50;  ///< voxel edge in whole cm (map_params_problem enforces it)
  VoxelGrid grid_;
  FrameRing ring_;
  FrameScratch group_;
  FrameScratch downsample_;
  std::uint32_t points_per_frame_ = 0;  ///< MapStorageView::points_per_frame
  /// Column tops the current carve_frame() call has marked observed (b): a repeated
  /// mark by the same frame changes nothing, so it skips the table probe.
  RecentKeyFilter<9> marked_tops_;
  /// Their table writes, prefetched and written a few marks later (mark_queue.hpp).
  MarkQueue<64> mark_queue_;
  /// Per z index inside a brick: which bits of carve_beam's 16-bit column word
  /// lie within unobserved_column_depth below the voxel (set by init()).
  std::array<std::uint32_t, 1u << kBrickShift> look_down_mask_{};
  bool has_downsample_ = false;
  std::uint32_t next_seq_ = 1;
  MapStats stats_;
};

}  // namespace skyray
