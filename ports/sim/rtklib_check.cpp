#include "ports/sim/rtklib_check.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "ports/io/error_stats.hpp"
#include "ports/io/track_readers.hpp"

namespace fs = std::filesystem;

namespace skyray::sim {
namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

// The nav list from dataset.yaml's `nav: [a, b]` line (the simulator writes it on one line).
std::vector<std::string> nav_files(const fs::path& dir) {
  std::ifstream in(dir / "dataset.yaml");
  std::string line;
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    const auto k = line.find("nav: [");
    if (k == std::string::npos) continue;
    std::string list = line.substr(k + 6);
    list = list.substr(0, list.find(']'));
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const auto b = item.find_first_not_of(' ');
      if (b != std::string::npos) out.push_back((dir / item.substr(b)).string());
    }
  }
  return out;
}

Eigen::Vector3d ecef_of(double lat_deg, double lon_deg, double h_m) {
  Geodetic g;
  g.lat_rad = lat_deg * kDegToRad;
  g.lon_rad = lon_deg * kDegToRad;
  g.height_m = h_m;
  return geodetic_to_ecef(g);
}

}  // namespace

bool run_rtklib_check(const std::string& dataset_dir, double elmask_deg, RtklibCheck* out, std::string* err) {
  *out = RtklibCheck{};
  const fs::path dir(dataset_dir);
  const fs::path conf = dir / "sim" / "spp.conf";
  const fs::path pos = dir / "sim" / "rtklib.pos";
  fs::create_directories(dir / "sim");
  {
    std::ofstream c(conf);
    // Same settings as /work/shared/data/hk-tst-2019-m8t-drive/spp.conf, GPS+GAL+BDS (1+8+32).
    c << "pos1-posmode       =single\npos1-frequency     =l1\npos1-navsys        =41\n"
      << "pos1-elmask        =" << elmask_deg << "\npos1-snrmask_r     =off\npos1-ionoopt       =brdc\n"
      << "pos1-tropopt       =saas\npos1-sateph        =brdc\nout-solformat      =llh\nout-outhead        =on\n"
      << "out-outopt         =on\nout-timesys        =gpst\nout-timeform       =tow\nout-timendec       =3\n"
      << "out-height         =ellipsoidal\n";
    if (!c) {
      *err = conf.string() + ": cannot write";
      return false;
    }
  }
  const std::vector<std::string> navs = nav_files(dir);
  if (navs.empty()) {
    *err = (dir / "dataset.yaml").string() + ": no gnss nav files listed";
    return false;
  }
  std::string cmd = "rnx2rtkp -k " + quote(conf.string()) + " -p 0 -o " + quote(pos.string()) + " " +
                    quote((dir / "gnss/obs.rnx").string());
  for (const std::string& n : navs) cmd += " " + quote(n);
  cmd += " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    *err = "rnx2rtkp failed: " + cmd;
    return false;
  }
  std::vector<ports::TrackPoint> sol, truth;
  std::vector<int> q;
  ports::ParseError perr;
  if (!ports::read_rtklib_pos(pos.string(), &sol, &q, &perr) ||
      !ports::read_truth_csv((dir / "truth/truth.csv").string(), 0, &truth, &perr)) {
    *err = perr.to_string();
    return false;
  }
  for (const ports::TrackPoint& t : truth)
    if (std::fabs(t.t_s - std::round(t.t_s)) < 1e-6) ++out->epochs_obs;
  out->epochs_solved = static_cast<int>(sol.size());
  std::vector<double> e2, e3;
  for (const ports::TrackPoint& s : sol) {
    const ports::TrackPoint* t = ports::nearest(truth, s.t_s, 0.01);
    if (t == nullptr) continue;
    e2.push_back(ports::horizontal_error_m(t->lat_deg, t->lon_deg, t->height_m, s.lat_deg, s.lon_deg, s.height_m));
    e3.push_back((ecef_of(t->lat_deg, t->lon_deg, t->height_m) - ecef_of(s.lat_deg, s.lon_deg, s.height_m)).norm());
  }
  out->epochs_compared = static_cast<int>(e2.size());
  const ports::ErrorStats s2 = ports::summarize(e2), s3 = ports::summarize(e3);
  out->mean_2d_m = s2.mean;
  out->max_2d_m = s2.max;
  out->mean_3d_m = s3.mean;
  out->max_3d_m = s3.max;
  return true;
}

std::string format_rtklib_check(const RtklibCheck& c) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "rtklib_epochs_obs %d\nrtklib_epochs_solved %d\nrtklib_epochs_compared %d\n"
                "rtklib_mean_2d_m %.3f\nrtklib_max_2d_m %.3f\nrtklib_mean_3d_m %.3f\nrtklib_max_3d_m %.3f\n",
                c.epochs_obs, c.epochs_solved, c.epochs_compared, c.mean_2d_m, c.max_2d_m, c.mean_3d_m, c.max_3d_m);
  return buf;
}

int run_rtklib_check_command(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: rtklib-check <dataset-dir> [--elmask-deg D]\n");
    return 2;
  }
  double elmask = 15.0;
  for (int i = 2; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--elmask-deg") elmask = std::atof(argv[i + 1]);
  RtklibCheck c;
  std::string err;
  if (!run_rtklib_check(argv[1], elmask, &c, &err)) {
    std::fprintf(stderr, "rtklib-check: %s\n", err.c_str());
    return 2;
  }
  std::printf("%s", format_rtklib_check(c).c_str());
  return 0;
}

}  // namespace skyray::sim
