// Local map of the registration: the last N registered (downsampled) frames and
// a fixed-size hash of voxels holding the exact integer moments (count, sum,
// sum of outer products, in centimetres) of the points inside. Each voxel thus
// knows its mean and covariance, i.e. a local plane, without a point list.
// The core/map VoxelGrid keeps counts and centroid sums only (no second
// moments), so this is its companion at the registration's own voxel size.
//
// Frames enter and leave whole (ring of N frames), and the moments are
// integers, so evicting a frame is the exact inverse of inserting it (no float
// drift over a long drive). Planes are fitted lazily, once per voxel change,
// and cached in the slot.
//
// Full policy (as core/map): a new voxel is refused when the table is above
// max_load or no free slot lies within max_probe of home; the point is then not
// stored (so evict never removes what was never added) and counted.
// Deletion is backward-shift (no tombstones).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"

namespace skyray {

/// One voxel: exact moments of its points (cm, relative to the voxel's min
/// corner), how many window frames contributed, and the cached plane. 120 bytes.
struct PlaneVoxel {
  std::uint64_t key = ~std::uint64_t{0};  ///< packed voxel key; all ones = free slot
  std::uint32_t count = 0;
  std::uint32_t last_insert_seq = 0;  ///< newest frame that added points (counts frames once)
  std::uint32_t last_evict_seq = 0;   ///< newest frame whose points were removed
  std::uint16_t frames_seen = 0;      ///< window frames with points here
  std::uint8_t plane_state = 0;  ///< 0 = not fitted since the last change, 1 = plane, 2 = no plane
  std::uint8_t pad = 0;
  std::int64_t sum_cm[3] = {0, 0, 0};
  std::int64_t sum_sq_cm2[6] = {0, 0, 0, 0, 0, 0};  ///< xx xy xz yy yz zz
  float mean_m[3] = {0, 0, 0};                      ///< map frame [m]
  float normal[3] = {0, 0, 0};
};

/// A stored point: map-frame centimetres (exact key and moments on evict).
struct MapPointCm {
  std::int32_t x = 0, y = 0, z = 0;
};

struct PlaneMapFrame {
  std::uint32_t first = 0;  ///< index of its first point in the point ring
  std::uint32_t count = 0;
  std::uint32_t seq = 0;    ///< insertion number (1, 2, ...)
};

struct PlaneMapStorageView {
  Span<PlaneVoxel> slots;        ///< power of two
  Span<PlaneMapFrame> frames;    ///< ring of N frames
  Span<MapPointCm> points;       ///< frames.size() * points_per_frame
  std::uint32_t points_per_frame = 0;
};

/// Plane of a voxel for a point-to-plane residual.
struct VoxelPlane {
  Eigen::Vector3d mean_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

struct PlaneMapParams {
  double voxel_size_m = 1.0;
  std::uint32_t min_plane_points = 6;
  double max_planarity = 0.08;
  double min_plane_extent_m = 0.12;
  /// A plane is only used when this many window frames saw the voxel: a moving
  /// object leaves each voxel of its trail in one or two sweeps (a bus ahead at
  /// our speed would otherwise hold us still), a static surface stays [-]
  std::uint32_t min_plane_frames = 3;
  std::uint32_t max_probe = 32;
  double max_load = 0.85;
};

class PlaneVoxelMap {
 public:
  Status init(const PlaneMapParams& params, const PlaneMapStorageView& storage);
  void clear();

  /// Adds a frame of map-frame points (evicting the oldest frame when the ring
  /// is full). Points beyond points_per_frame or refused by the table are
  /// dropped and counted; returns kCapacityExceeded then (the frame is kept).
  Status insert_frame(Span<const Eigen::Vector3d> points_map_m);

  /// Plane of the voxel holding the point, or of the nearest planar voxel mean
  /// among the 8 voxels closest to it (the 2x2x2 block), within max_dist_m of
  /// its mean. False when none.
  bool nearest_plane(const Eigen::Vector3d& p_m, double max_dist_m, VoxelPlane* out);
  /// Plane of voxel (ix, iy, iz) if it has one.
  bool plane_at(std::int32_t ix, std::int32_t iy, std::int32_t iz, VoxelPlane* out);

  std::uint32_t frames() const { return n_frames_; }
  std::uint32_t occupied_voxels() const { return occupied_; }
  std::uint64_t refused_points() const { return refused_; }
  double voxel_size_m() const { return params_.voxel_size_m; }
  std::int32_t voxel_index(double c_m) const;

 private:
  PlaneVoxel* find(std::uint64_t key);
  PlaneVoxel* find_or_add(std::uint64_t key);
  void erase(PlaneVoxel* slot);
  bool add_point(const MapPointCm& p, int sign, std::uint32_t seq);
  bool fit(PlaneVoxel* v);
  void evict_oldest();

  PlaneMapParams params_;
  PlaneMapStorageView st_;
  std::uint32_t mask_ = 0;
  std::int32_t voxel_cm_ = 100;
  double inv_voxel_ = 1.0;
  std::uint32_t n_frames_ = 0, head_ = 0;  ///< head_ = ring index of the oldest frame
  std::uint32_t next_seq_ = 1;
  std::uint32_t occupied_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace skyray
