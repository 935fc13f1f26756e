#include "ports/report/registration_eval.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ports/dataset/dataset_config.hpp"

namespace skyray::ports {
namespace {

constexpr double kRadToDegree = 180.0 / 3.14159265358979323846;

struct Rt {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
};

Rt at(const std::vector<TimedPose>& track, double t_s, std::size_t* hint) {
  const InterpolatedPose p = interpolate_pose(Span<const TimedPose>(track.data(), track.size()), t_s, hint);
  return Rt{p.q.normalized().toRotationMatrix(), p.t_m};
}

}  // namespace

RegistrationAccuracy evaluate_registration(const std::vector<TimedPose>& est, const std::vector<TimedPose>& truth,
                                           double window_s, double min_path_m) {
  RegistrationAccuracy acc;
  if (est.size() < 2 || truth.size() < 2) return acc;
  // Path length along the truth at each estimate time (cumulative).
  std::vector<Rt> tr(est.size());
  std::vector<double> path(est.size(), 0.0);
  std::size_t hint = 1;
  for (std::size_t i = 0; i < est.size(); ++i) {
    tr[i] = at(truth, est[i].t_s, &hint);
    if (i > 0) path[i] = path[i - 1] + (tr[i].t - tr[i - 1].t).norm();
  }
  const double t_first = est.front().t_s;
  std::size_t j = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double rel = est[i].t_s - t_first;
    if (std::fabs(rel - std::round(rel)) > 1e-3) continue;  // windows start on whole seconds
    while (j < est.size() && est[j].t_s < est[i].t_s + window_s - 1e-3) ++j;
    if (j >= est.size()) break;
    const double len = path[j] - path[i];
    if (len < min_path_m) continue;
    const Eigen::Matrix3d re0 = est[i].q.normalized().toRotationMatrix(), re1 = est[j].q.normalized().toRotationMatrix();
    const Eigen::Matrix3d r_rel_est = re0.transpose() * re1;
    const Eigen::Vector3d t_rel_est = re0.transpose() * (est[j].t_m - est[i].t_m);
    const Eigen::Matrix3d r_rel_true = tr[i].r.transpose() * tr[j].r;
    const Eigen::Vector3d t_rel_true = tr[i].r.transpose() * (tr[j].t - tr[i].t);
    WindowError w;
    w.t0_s = rel;
    w.path_m = len;
    const Eigen::Vector3d dt = t_rel_est - t_rel_true;
    w.translation_pct = 100.0 * dt.norm() / len;
    w.rotation_deg_per_m = Eigen::AngleAxisd(r_rel_true.transpose() * r_rel_est).angle() * kRadToDegree / len;
    w.vertical_m = (tr[i].r * dt).z();
    acc.windows.push_back(w);
  }
  for (const WindowError& w : acc.windows) {
    acc.mean_translation_pct += w.translation_pct;
    acc.mean_rotation_deg_per_m += w.rotation_deg_per_m;
    acc.mean_abs_vertical_m += std::fabs(w.vertical_m);
    acc.max_translation_pct = std::fmax(acc.max_translation_pct, w.translation_pct);
    acc.max_rotation_deg_per_m = std::fmax(acc.max_rotation_deg_per_m, w.rotation_deg_per_m);
    acc.max_abs_vertical_m = std::fmax(acc.max_abs_vertical_m, std::fabs(w.vertical_m));
  }
  if (!acc.windows.empty()) {
    const double n = static_cast<double>(acc.windows.size());
    acc.mean_translation_pct /= n;
    acc.mean_rotation_deg_per_m /= n;
    acc.mean_abs_vertical_m /= n;
  }
  return acc;
}

int run_registration_eval(int argc, char** argv) {
  double window_s = 20.0;
  std::vector<std::string> dirs;
  std::string track_out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--window-s" && i + 1 < argc) window_s = std::atof(argv[++i]);
    else if (a == "--write-tum" && i + 1 < argc) track_out = argv[++i];
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "usage: skyray_registration_eval <dataset-dir>... [--window-s 20] [--write-tum prefix]\n");
      return 2;
    } else dirs.push_back(a);
  }
  if (dirs.empty() || !(window_s > 0.0)) {
    std::fprintf(stderr, "usage: skyray_registration_eval <dataset-dir>... [--window-s 20] [--write-tum prefix]\n");
    return 2;
  }
  std::printf("| dataset | sweeps | windows | transl. mean / max [%%] | rot. mean / max [deg/m] | "
              "vertical mean / max [m] | CPU per sweep [ms] | degenerate / too few / no ground |\n");
  std::printf("|---|---:|---:|---|---|---|---:|---|\n");
  for (const std::string& dir : dirs) {
    DatasetConfig cfg;
    ParseError pe;
    std::vector<FrameEntry> frames;
    std::vector<TimedPose> attitude, truth;
    if (!load_dataset_config(dir, false, &cfg, &pe) || !read_frames_csv(cfg.lidar_frames, &frames, &pe) ||
        (!cfg.attitude.empty() && !read_attitude_csv(cfg.attitude, &attitude, &pe)) ||
        !read_poses_tum(cfg.root + "/truth/lidar_poses.tum", &truth, &pe)) {
      std::fprintf(stderr, "skyray_registration_eval: %s\n", pe.to_string().c_str());
      return 2;
    }
    const auto& q = cfg.extrinsics.lidar_to_body_quat_wxyz;
    std::vector<BuiltinOdometryFrame> recs;
    BuiltinOdometryStats st;
    if (!compute_builtin_odometry(frames, attitude, Eigen::Quaterniond(q[0], q[1], q[2], q[3]), RegistrationParams(),
                                  &recs, &st, &pe)) {
      std::fprintf(stderr, "skyray_registration_eval: %s\n", pe.to_string().c_str());
      return 2;
    }
    const std::vector<TimedPose> est = poses_of(recs);
    if (!track_out.empty()) {
      const std::string path = track_out + std::to_string(&dir - dirs.data()) + ".tum";
      if (std::FILE* f = std::fopen(path.c_str(), "w")) {
        for (const TimedPose& p : est)
          std::fprintf(f, "%.3f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t_s, p.t_m.x(), p.t_m.y(), p.t_m.z(), p.q.x(),
                       p.q.y(), p.q.z(), p.q.w());
        std::fclose(f);
      }
    }
    const RegistrationAccuracy a = evaluate_registration(est, truth, window_s);
    std::printf("| %s | %d | %zu | %.3f / %.3f | %.4f / %.4f | %.3f / %.3f | %.1f | %d / %d / %d |\n", cfg.name.c_str(),
                st.frames, a.windows.size(), a.mean_translation_pct, a.max_translation_pct, a.mean_rotation_deg_per_m,
                a.max_rotation_deg_per_m, a.mean_abs_vertical_m, a.max_abs_vertical_m,
                st.frames > 0 ? 1e3 * st.registration_cpu_s / st.frames : 0.0, st.degenerate, st.too_few_points,
                st.no_ground);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace skyray::ports
