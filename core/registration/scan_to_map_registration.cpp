#include "core/registration/scan_to_map_registration.hpp"

#include <cmath>

#include "core/registration/symmetric_eigen.hpp"
#include "core/solver/small_cholesky.hpp"

namespace skyray {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d orthonormalised(const Eigen::Matrix3d& r) { return Eigen::Quaterniond(r).normalized().toRotationMatrix(); }

bool finite_quat(const Eigen::Quaterniond& q) {
  const double n = q.norm();
  return std::isfinite(n) && std::fabs(n - 1.0) < 1e-2;
}

}  // namespace

Status ScanToMapRegistration::init(const RegistrationParams& params, const RegistrationStorageView& storage,
                                   const Eigen::Quaterniond& q_body_lidar) {
  if (!finite_quat(q_body_lidar) || storage.map_idx.size() != storage.map_points.size() ||
      storage.source_idx.size() != storage.source_points.size() ||
      storage.source_idx.size() != storage.source_is_ground.size() || storage.source_idx.empty() ||
      storage.map_frac.size() != storage.map_idx.size() || storage.source_frac.size() != storage.source_idx.size() ||
      storage.map_idx.empty() || !(params.source_downsample_m > 0.0) || !(params.map_downsample_m > 0.0) ||
      !(params.min_range_m >= 0.0) || !(params.max_range_m > params.min_range_m) || params.max_iterations == 0)
    return Status::kInvalidArgument;
  if (!downsampler_.init(storage.downsample_table)) return Status::kInvalidArgument;
  PlaneMapParams mp;
  mp.voxel_size_m = params.voxel_size_m;
  mp.min_plane_points = params.min_plane_points;
  mp.max_planarity = params.max_planarity;
  mp.min_plane_extent_m = params.min_plane_extent_m;
  mp.min_plane_frames = params.min_plane_frames;
  const Status s = map_.init(mp, storage.map);
  if (s != Status::kOk) return s;
  params_ = params;
  st_ = storage;
  r_body_lidar_ = q_body_lidar.normalized().toRotationMatrix();
  reset();
  return Status::kOk;
}

void ScanToMapRegistration::reset() {
  map_.clear();
  frames_ = 0;
  last_ = Pose();
  velocity_m_s_.setZero();
  omega_rad_s_.setZero();
  last_had_attitude_ = false;
  dev_sum_sq_ = 0.0;
  dev_n_ = 0;
  fallbacks_in_row_ = 0;
}

std::uint32_t ScanToMapRegistration::prepare_points(const RegistrationInput& in, const Pose& pred,
                                                    RegistrationResult* out) {
  // Motion compensation, split in two. Rotation: the body rate of the input
  // (AHRS/gyro), else the turn rate of the last two registered poses. Not the
  // AHRS attitude differenced over one sweep: its 0.15 deg white heading noise
  // over 0.1 s is a 2 deg/s error. And the pose-derived rate feeds each frame's
  // rotation error into the next one's de-skew (measured on the medium drive:
  // rms residual 0.03 -> 0.13 m within 10 s behind a bus).
  // Translation: the point is moved by frac x (t_k - t_{k-1}), frac = firing
  // time / frame interval, *inside* the optimisation, since t_k is what is
  // estimated; a velocity from earlier frames has the same feedback problem.
  SweepMotion m;
  m.omega_rad_s = in.have_rate ? Eigen::Vector3d(r_body_lidar_.transpose() * in.omega_body_rad_s)
                               : Eigen::Vector3d(pred.r.transpose() * omega_rad_s_);
  const double interval_s = frames_ > 0 ? in.t_s - last_t_s_ : 0.0;
  const bool timed = params_.motion_compensation && in.point_time_s.size() == in.points.size() && interval_s > 0.0;
  auto compensate = [&](std::uint32_t i, float* frac) {
    double dt = timed ? static_cast<double>(in.point_time_s[i]) : 0.0;
    if (!std::isfinite(dt)) dt = 0.0;
    *frac = static_cast<float>(dt / (interval_s > 0.0 ? interval_s : 1.0));
    return deskew_point(in.points[i], dt, m);
  };
  const std::uint32_t n_map = downsampler_.run(in.points, params_.map_downsample_m, params_.min_range_m,
                                               params_.max_range_m, st_.map_idx);
  for (std::uint32_t k = 0; k < n_map; ++k) st_.map_points[k] = compensate(st_.map_idx[k], &st_.map_frac[k]);
  const std::uint32_t n_src = downsampler_.run(in.points, params_.source_downsample_m, params_.min_range_m,
                                               params_.max_range_m, st_.source_idx);
  for (std::uint32_t k = 0; k < n_src; ++k) st_.source_points[k] = compensate(st_.source_idx[k], &st_.source_frac[k]);
  out->map_points = n_map;
  out->source_points = n_src;
  return n_src;
}

void ScanToMapRegistration::mark_ground(std::uint32_t n_map, std::uint32_t n_src, const Pose& pred,
                                        RegistrationResult* out) {
  // The road under the vehicle: the most populated 5 cm height bin (heights
  // along the predicted gravity direction, which the AHRS knows absolutely)
  // among points 0.5-4 m below the sensor and 3-20 m away horizontally.
  constexpr int kBins = 70;
  std::uint32_t hist[kBins] = {};
  const Eigen::RowVector3d up = pred.r.row(2);
  const double rmin2 = params_.ground_min_radius_m * params_.ground_min_radius_m;
  const double rmax2 = params_.ground_max_radius_m * params_.ground_max_radius_m;
  auto horizontal2 = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d w = pred.r * p;
    return w.x() * w.x() + w.y() * w.y();
  };
  for (std::uint32_t k = 0; k < n_map; ++k) {
    const Eigen::Vector3d& p = st_.map_points[k];
    const double h2 = horizontal2(p);
    if (h2 < rmin2 || h2 > rmax2) continue;
    const double z = up * p;
    const int b = static_cast<int>((-z - 0.5) / 0.05);
    if (b >= 0 && b < kBins) ++hist[b];
  }
  int best = -1;
  std::uint32_t best_n = 0;
  for (int b = 0; b < kBins; ++b) {
    const std::uint32_t n3 = hist[b] + (b > 0 ? hist[b - 1] : 0) + (b + 1 < kBins ? hist[b + 1] : 0);
    if (n3 > best_n) {
      best_n = n3;
      best = b;
    }
  }
  out->ground_points = 0;
  for (std::uint32_t k = 0; k < n_src; ++k) st_.source_is_ground[k] = 0;
  if (best < 0 || best_n < params_.min_ground_points) {
    out->health.no_ground = true;
    return;
  }
  const double road_z = -(0.5 + (best + 0.5) * 0.05);
  out->sensor_height_m = -road_z;
  for (std::uint32_t k = 0; k < n_src; ++k) {
    const Eigen::Vector3d& p = st_.source_points[k];
    const double h2 = horizontal2(p);
    if (h2 > rmax2) continue;
    if (std::fabs(up * p - road_z) < params_.ground_band_m) {
      st_.source_is_ground[k] = 1;
      ++out->ground_points;
    }
  }
  if (out->ground_points < params_.min_ground_points / 4) out->health.no_ground = true;
}

void ScanToMapRegistration::optimise(const Pose& pred, const Eigen::Matrix3d& r_abs, std::uint32_t n_src, Pose* pose,
                                     RegistrationResult* out) {
  const double tau = out->threshold_m;
  const double kappa = tau / 3.0;
  // A point on a voxel's plane lies within the voxel's half diagonal (0.87 v)
  // of its mean; farther means it belongs to something else.
  const double gate = params_.voxel_size_m;
  const double cos_ground = std::cos(params_.ground_normal_max_deg * kDeg);
  const double len = params_.degeneracy_length_m;
  // Priors, as informations on the rotation part (left perturbation):
  // roll/pitch against the AHRS absolute attitude, yaw against the
  // prediction's yaw offset from the AHRS (the heading bias is slow).
  const double w_tilt = 1.0 / std::pow(params_.tilt_prior_sigma_deg * kDeg, 2);
  const double w_yaw = 1.0 / std::pow(params_.yaw_prior_sigma_deg * kDeg, 2);
  const double yaw_offset = log_so3(pred.r * r_abs.transpose()).z();
  const bool use_priors = !out->health.no_attitude;
  Vec6 scale;
  scale << len, len, len, 1.0, 1.0, 1.0;
  for (std::uint32_t it = 0; it < params_.max_iterations; ++it) {
    Mat6 h = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    std::uint32_t n = 0, n_ground = 0;
    double sum_r2 = 0.0;
    const Eigen::Vector3d step = pose->t - last_.t;  // translation over the last frame interval
    for (std::uint32_t k = 0; k < n_src; ++k) {
      const Eigen::Vector3d rq = pose->r * st_.source_points[k];
      const double frac = deskew_translation_ ? st_.source_frac[k] : 0.0;
      const Eigen::Vector3d pw = rq + pose->t + frac * step;
      VoxelPlane pl;
      if (!map_.nearest_plane(pw, gate, &pl)) continue;
      const bool road_voxel = std::fabs(pl.normal.z()) > cos_ground;
      const bool road_point = st_.source_is_ground[k] != 0;
      if (road_point && !road_voxel) continue;  // road points only meet the road
      const double r = pl.normal.dot(pw - pl.mean_m);
      if (std::fabs(r) > tau) continue;
      const double u = r / kappa;
      double w = 1.0 / ((1.0 + u * u) * (1.0 + u * u));  // Geman-McClure
      if (road_point) {
        w *= params_.ground_weight;
        ++n_ground;
      }
      Vec6 j;
      // Update R <- Exp(dtheta) R, t <- t + dt; the in-loop de-skew makes the
      // point move by (1 + frac) dt.
      j.head<3>() = rq.cross(pl.normal);
      j.tail<3>() = (1.0 + frac) * pl.normal;
      h.noalias() += (w * j) * j.transpose();
      g += w * r * j;
      sum_r2 += r * r;
      ++n;
    }
    out->correspondences = n;
    out->ground_correspondences = n_ground;
    out->iterations = it + 1;
    out->rms_residual_m = n > 0 ? std::sqrt(sum_r2 / n) : 0.0;
    if (n < params_.min_correspondences) {
      out->health.too_few_points = true;
      *pose = pred;
      return;
    }
    // Degeneracy: eigenvalues of the LiDAR-only Hessian with rotations scaled
    // to displacements at degeneracy_length_m, per correspondence.
    const Mat6 hs = scale.asDiagonal() * h * scale.asDiagonal();
    const SymmetricEigen<6> es = symmetric_eigen<6>(hs / static_cast<double>(n));
    const Vec6 ev = es.values;
    std::uint32_t bad = 0;
    for (int i = 0; i < 6; ++i)
      if (!(ev(i) >= params_.min_eigen_per_point)) ++bad;
    out->degenerate_directions = bad;
    out->min_eigen_per_point = ev(0);
    out->weakest_direction = es.vectors.col(0);
    out->health.degenerate = bad > 0;

    Mat6 ht = h;
    Vec6 gt = g;
    if (use_priors) {
      Eigen::Vector3d e = log_so3(pose->r * r_abs.transpose());
      e.z() -= yaw_offset;
      ht(0, 0) += w_tilt;
      ht(1, 1) += w_tilt;
      ht(2, 2) += w_yaw;
      gt(0) += w_tilt * e.x();
      gt(1) += w_tilt * e.y();
      gt(2) += w_yaw * e.z();
    }
    SmallCholesky<6> chol;
    if (!chol.compute(ht + 1e-9 * Mat6::Identity())) {
      out->health.degenerate = true;
      *pose = pred;
      return;
    }
    Vec6 dx = -chol.solve(gt);
    if (bad > 0) {
      // Solution remapping: no update along directions the LiDAR cannot see;
      // they keep the prediction (AHRS rotation, constant velocity).
      const Vec6 ds = dx.cwiseQuotient(scale);
      Vec6 kept = Vec6::Zero();
      for (int i = 0; i < 6; ++i)
        if (ev(i) >= params_.min_eigen_per_point) kept += es.vectors.col(i) * es.vectors.col(i).dot(ds);
      dx = kept.cwiseProduct(scale);
    }
    const Eigen::Matrix3d dr = exp_so3(dx.head<3>());
    pose->r = orthonormalised(dr * pose->r);
    pose->t = pose->t + dx.tail<3>();
    if (dx.tail<3>().norm() + 10.0 * dx.head<3>().norm() < params_.convergence_m) break;
  }
}

void ScanToMapRegistration::update_threshold(const Pose& pred, const Pose& est) {
  // KISS-ICP's adaptive threshold: the prediction's error (translation plus the
  // rotation error seen at 20 m) bounds how far a true correspondence can be.
  const double dth = log_so3(pred.r.transpose() * est.r).norm();
  const double dev = (pred.t - est.t).norm() + 20.0 * dth;
  dev_sum_sq_ += dev * dev;
  ++dev_n_;
}

RegistrationResult ScanToMapRegistration::register_frame(const RegistrationInput& in) {
  RegistrationResult out;
  out.input_points = static_cast<std::uint32_t>(in.points.size());
  if (!std::isfinite(in.t_s) || (frames_ > 0 && !(in.t_s > last_t_s_)) ||
      (in.have_attitude && !finite_quat(in.q_enu_body)) || (in.have_rate && !in.omega_body_rad_s.allFinite()) ||
      (!in.point_time_s.empty() && in.point_time_s.size() != in.points.size())) {
    out.status = Status::kInvalidArgument;
    return out;
  }
  out.health.no_attitude = !in.have_attitude;
  const Eigen::Matrix3d r_abs =
      in.have_attitude ? in.q_enu_body.normalized().toRotationMatrix() * r_body_lidar_ : last_.r;

  // Step 1: prediction.
  Pose pred;
  const double dt = frames_ > 0 ? in.t_s - last_t_s_ : 0.0;
  if (frames_ == 0) {
    pred.r = r_abs;
    pred.t.setZero();
  } else {
    const Eigen::Matrix3d dr = in.have_attitude && last_had_attitude_ ? last_r_ahrs_.transpose() * r_abs
                                                                      : exp_so3(last_.r.transpose() * omega_rad_s_ * dt);
    pred.r = orthonormalised(last_.r * dr);
    pred.t = last_.t + velocity_m_s_ * dt;
  }
  // Step 2: compensation and downsampling.
  const std::uint32_t n_src = prepare_points(in, pred, &out);
  mark_ground(out.map_points, n_src, pred, &out);
  // Until a few motion statistics exist the speed is unknown: the wide start
  // threshold lets the second sweep find its matches up to ~20 m/s.
  if (dev_n_ < 3) {
    out.threshold_m = params_.initial_threshold_m;
  } else {
    out.threshold_m = params_.threshold_sigmas * std::sqrt(dev_sum_sq_ / dev_n_);
    if (out.threshold_m < params_.min_threshold_m) out.threshold_m = params_.min_threshold_m;
    if (out.threshold_m > params_.max_threshold_m) out.threshold_m = params_.max_threshold_m;
  }

  deskew_translation_ = frames_ > params_.warmup_frames;
  // Step 3-4: registration, unless the map is empty.
  Pose est = pred;
  if (frames_ == 0 || map_.frames() == 0) {
    out.health.first_frame = true;
  } else if (n_src < params_.min_source_points) {
    out.health.too_few_points = true;
  } else {
    optimise(pred, r_abs, n_src, &est, &out);
    if (!out.health.too_few_points) update_threshold(pred, est);
  }
  // Step 5: the compensated sweep enters the local map, unless its pose is a
  // mere prediction (it would smear the map); a long run of those restarts
  // the map at the predicted pose.
  fallbacks_in_row_ = out.health.too_few_points ? fallbacks_in_row_ + 1 : 0;
  if (fallbacks_in_row_ >= params_.max_fallbacks_before_restart) {
    map_.clear();
    fallbacks_in_row_ = 0;
    out.health.first_frame = true;
  }
  // Warm-up: the velocity is unknown for the first sweeps, so they are
  // registered and mapped rigidly (consistently skewed); at the end of the
  // warm-up the map restarts from the first fully compensated sweep. Mixing a
  // skewed first sweep with compensated ones biased the start by 0.3-2.4 m
  // (medium drive, and a 15 m/s synthetic street).
  const bool end_of_warmup = frames_ == params_.warmup_frames && params_.motion_compensation &&
                             !out.health.too_few_points && !out.health.first_frame;
  if (end_of_warmup) map_.clear();
  if (!out.health.too_few_points || out.health.first_frame || end_of_warmup) {
    const Eigen::Vector3d step =
        frames_ >= params_.warmup_frames ? Eigen::Vector3d(est.t - last_.t) : Eigen::Vector3d::Zero();
    for (std::uint32_t k = 0; k < out.map_points; ++k)
      st_.map_points[k] = est.r * st_.map_points[k] + est.t + static_cast<double>(st_.map_frac[k]) * step;
    if (map_.insert_frame(Span<const Eigen::Vector3d>(st_.map_points.data(), out.map_points)) != Status::kOk)
      out.health.map_truncated = true;
  }

  if (frames_ > 0 && dt > 0.0) {
    velocity_m_s_ = (est.t - last_.t) / dt;
    omega_rad_s_ = last_.r * log_so3(last_.r.transpose() * est.r) / dt;
  }
  last_ = est;
  last_t_s_ = in.t_s;
  last_r_ahrs_ = r_abs;
  last_had_attitude_ = in.have_attitude;
  ++frames_;
  out.q_map_lidar = Eigen::Quaterniond(est.r).normalized();
  out.t_map_lidar_m = est.t;
  return out;
}

}  // namespace skyray
