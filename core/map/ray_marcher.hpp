// RayMarcher: paper Alg. 2 (NLOS detection by marching a ray through the
// sliding-window map) on the hash grid, plus an exact voxel traversal.
//
// Fixed-step mode: from the antenna, step Delta d (eq. 3-5, with the eq. 4
// typo fixed: y_k = y_{k-1} + ...) up to D_thres; N_k = points in the 2x2x2
// voxels nearest the step point (a cube of 2 voxels that always contains the
// sphere of radius voxel/2 around it: the paper's kd-tree radius search
// becomes 8 table reads). Blocked when N_k > N_thres.
// DDA mode: every voxel the ray passes (Amanatides-Woo); blocked when a
// voxel's count > dda_count_threshold.
// Both skip empty 8^3 bricks in one step and stop as soon as the ray climbs
// above the highest occupied voxel. No heap, no recursion, bounded loops.
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/sliding_window_map.hpp"

namespace skyray {

enum class RayOutcome : std::uint8_t {
  kLos,            ///< reached D_thres or left the map's top without a block
  kNlos,           ///< blocked (N_k > N_thres)
  kLikelyBlocked,  ///< beyond-paper (b): entered never-observed space right above an occupied column
};

struct MarchResult {
  Status status = Status::kOk;  ///< kInvalidArgument for a non-finite origin/direction (outcome kLos then meaningless)
  RayOutcome outcome = RayOutcome::kLos;
  double distance_m = 0.0;      ///< along the ray, where the block (or the end) happened [m]
  Eigen::Vector3d blocking_point_m = Eigen::Vector3d::Zero();  ///< centroid of the blocking points, map frame
  std::uint32_t blocking_count = 0;  ///< N_k at the block
  std::uint32_t steps = 0;           ///< steps (or voxels) actually evaluated
  std::uint32_t profile_size = 0;    ///< entries written to the caller's profile span
  bool left_top = false;             ///< stopped early above the map's top
  /// kLikelyBlocked: the occupied top voxel of the column under the step (the wall (b) and (d) extend upward).
  VoxelKey column_top;
};

class RayMarcher {
 public:
  /// Uses the map's parameters; the second form overrides the query-side ones
  /// (march mode, step, thresholds, sweep rules) for the same map.
  explicit RayMarcher(const SlidingWindowMap& map) : map_(&map), params_(map.params()) {}
  RayMarcher(const SlidingWindowMap& map, const MapParams& query_params) : map_(&map), params_(query_params) {
    params_.voxel_size_m = map.params().voxel_size_m;  // geometry always follows the map
  }
  const MapParams& params() const { return params_; }
  /// Shortens (or restores) D_thres of this marcher: the reflector sweep cuts
  /// rays that can no longer win without copying the whole MapParams per ray.
  void set_max_distance_m(double d_m) { params_.max_distance_m = d_m; }
  const SlidingWindowMap& map() const { return *map_; }
  /// Marches from origin (map frame) along dir (map frame; renormalised when
  /// |dir| is within 1e-3 of 1, else kInvalidArgument). If profile is not
  /// empty, N_k of step k is written to profile[k] (saturated at 65535) for
  /// the first profile.size() steps; DDA mode writes per-voxel counts.
  MarchResult march(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                    Span<std::uint16_t> profile = Span<std::uint16_t>()) const;
  /// Same as march() but with explicit start distance and mode (Alg. 3 uses it).
  MarchResult march_from(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double start_m,
                         MarchMode mode, Span<std::uint16_t> profile) const;

 private:
  MarchResult march_fixed(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double start_m,
                          Span<std::uint16_t> profile) const;
  MarchResult march_dda(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double start_m,
                        Span<std::uint16_t> profile) const;
  const SlidingWindowMap* map_;
  MapParams params_;
};

}  // namespace skyray
