#include "ports/io/track_readers.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/geo/wgs84.hpp"
#include "ports/common/fixed_fields.hpp"

namespace skyray::ports {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(trim(cur));
  return out;
}

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

}  // namespace

bool read_truth_csv(const std::string& path, int week_hint, std::vector<TrackPoint>* out, ParseError* err) {
  std::ifstream in(path);
  if (!in) return fail(err, path, 0, "", "cannot open file");
  std::string l;
  long ln = 0;
  bool dataset_format = false;
  while (std::getline(in, l)) {
    ++ln;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (is_blank(l)) continue;
    if (ln == 1 && l.rfind("t,", 0) == 0) {
      dataset_format = true;
      continue;
    }
    const auto f = split(l, ',');
    double v[5] = {};
    const std::size_t need = dataset_format ? 4 : 5;
    if (f.size() < need) return fail(err, path, ln, "", "expected " + std::to_string(need) + " columns");
    for (std::size_t k = 0; k < need; ++k)
      if (!parse_real(f[k], &v[k])) return fail(err, path, ln, "column " + std::to_string(k + 1), "not a number");
    TrackPoint p;
    if (dataset_format) {
      p = {v[0], v[1], v[2], v[3]};
    } else {
      const int week = v[0] < 5000.0 ? static_cast<int>(v[0]) : week_hint;
      p = {GnssTime::from_week_tow(week, v[1]).to_seconds(), v[2], v[3], v[4]};
    }
    if (std::fabs(p.lat_deg) > 90.0 || std::fabs(p.lon_deg) > 360.0) return fail(err, path, ln, "lat/lon", "out of range");
    out->push_back(p);
  }
  std::sort(out->begin(), out->end(), [](const TrackPoint& a, const TrackPoint& b) { return a.t_s < b.t_s; });
  return true;
}

bool read_rtklib_pos(const std::string& path, std::vector<TrackPoint>* out, std::vector<int>* q, ParseError* err) {
  std::ifstream in(path);
  if (!in) return fail(err, path, 0, "", "cannot open file");
  std::string l;
  long ln = 0;
  bool ecef = false;  // out-solformat=xyz
  while (std::getline(in, l)) {
    ++ln;
    if (!l.empty() && l[0] == '%') {
      if (l.find("x-ecef") != std::string::npos) ecef = true;
      continue;
    }
    if (l.empty()) continue;
    const auto f = split_ws(l);
    if (f.size() < 7) return fail(err, path, ln, "", "expected week, TOW, lat, lon, height, Q, ns");
    double v[7];
    for (int k = 0; k < 7; ++k)
      if (!parse_real(f[static_cast<std::size_t>(k)], &v[k])) return fail(err, path, ln, "column " + std::to_string(k + 1), "not a number");
    TrackPoint p{GnssTime::from_week_tow(static_cast<int>(v[0]), v[1]).to_seconds(), v[2], v[3], v[4]};
    if (ecef) {
      const Geodetic g = ecef_to_geodetic(Eigen::Vector3d(v[2], v[3], v[4]));
      p.lat_deg = g.lat_rad * kRadToDeg;
      p.lon_deg = g.lon_rad * kRadToDeg;
      p.height_m = g.height_m;
    }
    out->push_back(p);
    if (q != nullptr) q->push_back(static_cast<int>(v[5]));
  }
  return true;
}

const TrackPoint* nearest(const std::vector<TrackPoint>& track, double t_s, double tol_s) {
  auto it = std::lower_bound(track.begin(), track.end(), t_s, [](const TrackPoint& p, double t) { return p.t_s < t; });
  const TrackPoint* best = nullptr;
  double best_dt = tol_s;
  for (auto c : {it, it == track.begin() ? it : it - 1}) {
    if (c == track.end()) continue;
    const double dt = std::fabs(c->t_s - t_s);
    if (dt <= best_dt) {
      best_dt = dt;
      best = &*c;
    }
  }
  return best;
}

}  // namespace skyray::ports
