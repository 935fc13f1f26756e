#include "ports/lidar_io/builtin_odometry.hpp"

#include <algorithm>
#include <ctime>

#include "core/registration/registration_storage.hpp"
#include "ports/lidar_io/point_file_reader.hpp"

namespace skyray::ports {
namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

Eigen::Vector3d body_rate_from_attitude(const std::vector<TimedPose>& attitude, double t_s, double half_window_s) {
  // Least-squares slope of the rotation vectors phi_i = Log(R_c^T R_i) over the
  // window: phi_i ~ omega (t_i - t_c). Fitting ~40 samples instead of
  // differencing two divides the AHRS's white noise by ~10.
  const Span<const TimedPose> att(attitude.data(), attitude.size());
  const InterpolatedPose c = interpolate_pose(att, t_s);
  if (c.status != Status::kOk) return Eigen::Vector3d::Zero();
  const Eigen::Quaterniond qc_inv = c.q.conjugate();
  Eigen::Vector3d num = Eigen::Vector3d::Zero();
  double den = 0.0;
  auto lo = std::lower_bound(attitude.begin(), attitude.end(), t_s - half_window_s,
                             [](const TimedPose& p, double t) { return p.t_s < t; });
  for (auto it = lo; it != attitude.end() && it->t_s <= t_s + half_window_s; ++it) {
    const Eigen::AngleAxisd aa(qc_inv * it->q);
    const double dt = it->t_s - t_s;
    num += dt * aa.angle() * aa.axis();
    den += dt * dt;
  }
  return den > 0.0 ? Eigen::Vector3d(num / den) : Eigen::Vector3d::Zero();
}

bool compute_builtin_odometry(const SweepSource& next, const std::vector<TimedPose>& attitude,
                              const Eigen::Quaterniond& q_body_lidar, const RegistrationParams& params,
                              std::vector<BuiltinOdometryFrame>* out, BuiltinOdometryStats* stats, ParseError* err) {
  out->clear();
  *stats = BuiltinOdometryStats();
  auto storage = std::make_unique<DefaultRegistrationStorage>();  // once, before the loop
  ScanToMapRegistration reg;
  if (reg.init(params, storage->view(), q_body_lidar) != Status::kOk) {
    err->set = true;
    err->message = "registration parameters rejected";
    return false;
  }
  const Span<const TimedPose> att(attitude.data(), attitude.size());
  std::size_t hint = 1;
  std::vector<LidarPoint> points;
  std::vector<float> times;
  double t_s = 0.0;
  while (true) {
    if (!next(&t_s, &points, &times, err)) {
      if (err->set) return false;
      break;
    }
    RegistrationInput in;
    in.t_s = t_s;
    in.points = Span<const LidarPoint>(points.data(), points.size());
    if (times.size() == points.size() && !points.empty()) in.point_time_s = Span<const float>(times.data(), times.size());
    else ++stats->without_point_times;
    if (!attitude.empty()) {
      const InterpolatedPose a = interpolate_pose(att, t_s, &hint);
      in.have_attitude = a.status == Status::kOk;
      in.q_enu_body = a.q;
      in.have_rate = in.have_attitude;
      in.omega_body_rad_s = body_rate_from_attitude(attitude, t_s + 0.05, 0.2);  // sweep middle
    }
    const double c0 = thread_cpu_s();
    const RegistrationResult r = reg.register_frame(in);
    stats->registration_cpu_s += thread_cpu_s() - c0;
    if (r.status != Status::kOk) continue;  // e.g. a repeated time stamp: sweep skipped
    ++stats->frames;
    stats->first_frame += r.health.first_frame;
    stats->too_few_points += r.health.too_few_points;
    stats->degenerate += r.health.degenerate;
    stats->no_ground += r.health.no_ground;
    stats->map_truncated += r.health.map_truncated;
    BuiltinOdometryFrame rec;
    rec.pose.t_s = t_s;
    rec.pose.q = r.q_map_lidar;
    rec.pose.t_m = r.t_map_lidar_m;
    rec.result = r;
    out->push_back(rec);
  }
  return true;
}

bool compute_builtin_odometry(const std::vector<FrameEntry>& frames, const std::vector<TimedPose>& attitude,
                              const Eigen::Quaterniond& q_body_lidar, const RegistrationParams& params,
                              std::vector<BuiltinOdometryFrame>* out, BuiltinOdometryStats* stats, ParseError* err) {
  std::size_t i = 0;
  const SweepSource next = [&](double* t_s, std::vector<LidarPoint>* points, std::vector<float>* times,
                               ParseError* e) {
    if (i >= frames.size()) return false;
    *t_s = frames[i].t_s;
    return read_point_file(frames[i++].path, points, e, times);
  };
  return compute_builtin_odometry(next, attitude, q_body_lidar, params, out, stats, err);
}

std::vector<TimedPose> poses_of(const std::vector<BuiltinOdometryFrame>& frames) {
  std::vector<TimedPose> p;
  p.reserve(frames.size());
  for (const BuiltinOdometryFrame& f : frames) p.push_back(f.pose);
  return p;
}

}  // namespace skyray::ports
