// Drives ScanToMapRegistration through a synthetic drive (synthetic_scan.hpp):
// true poses per frame, the AHRS given exactly (B = L here), per-point times.
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "core/registration/registration_storage.hpp"
#include "tests/unit/registration/synthetic_scan.hpp"

namespace skyray::test {

using SmallRegistrationStorage = StaticRegistrationStorage<30, 16384, 8192, 40000, 65536>;

struct TruePose {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

struct DriveStep {
  TruePose truth;
  RegistrationResult result;
  Eigen::Vector3d est_in_start_frame = Eigen::Vector3d::Zero();  ///< estimate relative to frame 0, truth axes
};

class RegistrationHarness {
 public:
  explicit RegistrationHarness(const RegistrationParams& p = RegistrationParams())
      : storage_(std::make_unique<SmallRegistrationStorage>()) {
    status = reg.init(p, storage_->view(), Eigen::Quaterniond::Identity());
  }
  /// Frame k at t = 0.1 k with the sensor moving from `pose` to `next` over the sweep.
  DriveStep step(const Scene& scene, const TruePose& pose, const TruePose& next, bool with_times = true,
                 std::size_t keep_points = 0) {
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double yaw_rate = (next.yaw_rad - pose.yaw_rad) / 0.1;
    sweep = cast_sweep(scene, rot, pose.pos, (next.pos - pose.pos) / 0.1, yaw_rate);
    if (keep_points > 0 && sweep.points.size() > keep_points) {
      sweep.points.resize(keep_points);
      sweep.time_s.resize(keep_points);
    }
    RegistrationInput in;
    in.t_s = 1000.0 + 0.1 * frames_;
    in.points = Span<const LidarPoint>(sweep.points.data(), sweep.points.size());
    if (with_times) in.point_time_s = Span<const float>(sweep.time_s.data(), sweep.time_s.size());
    in.have_attitude = true;
    in.q_enu_body = Eigen::Quaterniond(rot);
    in.have_rate = true;
    in.omega_body_rad_s = Eigen::Vector3d(0, 0, yaw_rate);
    DriveStep s;
    s.truth = pose;
    s.result = reg.register_frame(in);
    if (frames_ == 0) {
      first_est_ = s.result.t_map_lidar_m;
      first_truth_ = pose.pos;
    }
    s.est_in_start_frame = first_truth_ + (s.result.t_map_lidar_m - first_est_);
    ++frames_;
    return s;
  }

  Status status = Status::kOk;
  ScanToMapRegistration reg;
  Sweep sweep;

 private:
  std::unique_ptr<SmallRegistrationStorage> storage_;
  int frames_ = 0;
  Eigen::Vector3d first_est_ = Eigen::Vector3d::Zero(), first_truth_ = Eigen::Vector3d::Zero();
};

}  // namespace skyray::test
