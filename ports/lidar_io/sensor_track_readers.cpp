#include "ports/lidar_io/sensor_track_readers.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "ports/common/fixed_fields.hpp"

namespace skyray::ports {
namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  if (sep == ' ') {
    std::istringstream is(line);
    std::string w;
    while (is >> w) out.push_back(w);
    return out;
  }
  return split_csv(line, sep);
}

std::string strip(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

std::string folder_of(const std::string& path) {
  const std::size_t p = path.find_last_of('/');
  return p == std::string::npos ? std::string(".") : path.substr(0, p);
}

/// Calls row(fields, line_no) for each data line; header (if `header` non-empty) must match its first column.
template <typename F>
bool for_each_row(const std::string& path, char sep, const char* header_first, F row, ParseError* err) {
  std::ifstream f(path);
  if (!f) return fail(err, path, 0, "", "cannot open");
  std::string line;
  long no = 0;
  bool header_seen = header_first == nullptr;
  while (std::getline(f, line)) {
    ++no;
    const std::string t = strip(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> w = split(t, sep);
    for (std::string& s : w) s = strip(s);
    if (!header_seen) {
      if (w[0] != header_first) return fail(err, path, no, "header", std::string("expected a header starting '") + header_first + "'");
      header_seen = true;
      continue;
    }
    if (!row(w, no)) return false;
  }
  if (!header_seen) return fail(err, path, no, "header", "empty file");
  return true;
}

bool real_at(const std::vector<std::string>& w, std::size_t k, const std::string& path, long no, const char* field,
             double* v, ParseError* err) {
  if (k >= w.size() || !parse_real(w[k], v) || !std::isfinite(*v)) return fail(err, path, no, field, "not a number");
  return true;
}

bool increasing(double t, double* last, const std::string& path, long no, ParseError* err) {
  if (t < *last) return fail(err, path, no, "t", "time goes backwards");
  *last = t;
  return true;
}

}  // namespace

bool read_frames_csv(const std::string& path, std::vector<FrameEntry>* out, ParseError* err) {
  out->clear();
  const std::string dir = folder_of(path);
  double last = -1e300;
  return for_each_row(path, ',', "t", [&](const std::vector<std::string>& w, long no) {
    FrameEntry e;
    if (!real_at(w, 0, path, no, "t", &e.t_s, err) || !increasing(e.t_s, &last, path, no, err)) return false;
    if (w.size() < 2 || w[1].empty()) return fail(err, path, no, "file", "missing");
    e.path = w[1][0] == '/' ? w[1] : dir + "/" + w[1];
    out->push_back(e);
    return true;
  }, err);
}

bool read_attitude_csv(const std::string& path, std::vector<TimedPose>* out, ParseError* err) {
  out->clear();
  double last = -1e300;
  return for_each_row(path, ',', "t", [&](const std::vector<std::string>& w, long no) {
    TimedPose p;
    double q[4];
    static const char* names[4] = {"qw", "qx", "qy", "qz"};
    if (!real_at(w, 0, path, no, "t", &p.t_s, err) || !increasing(p.t_s, &last, path, no, err)) return false;
    for (int k = 0; k < 4; ++k)
      if (!real_at(w, static_cast<std::size_t>(k + 1), path, no, names[k], &q[k], err)) return false;
    p.q = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    if (std::fabs(p.q.norm() - 1.0) > 1e-2) return fail(err, path, no, "qw", "quaternion is not unit");
    p.q.normalize();
    out->push_back(p);
    return true;
  }, err);
}

bool read_poses_tum(const std::string& path, std::vector<TimedPose>* out, ParseError* err) {
  out->clear();
  double last = -1e300;
  return for_each_row(path, ' ', nullptr, [&](const std::vector<std::string>& w, long no) {
    static const char* names[8] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    double v[8];
    if (w.size() < 8) return fail(err, path, no, "line", "needs 8 values: t tx ty tz qx qy qz qw");
    for (int k = 0; k < 8; ++k)
      if (!real_at(w, static_cast<std::size_t>(k), path, no, names[k], &v[k], err)) return false;
    if (!increasing(v[0], &last, path, no, err)) return false;
    TimedPose p;
    p.t_s = v[0];
    p.t_m = Eigen::Vector3d(v[1], v[2], v[3]);
    p.q = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
    if (std::fabs(p.q.norm() - 1.0) > 1e-2) return fail(err, path, no, "qw", "quaternion is not unit");
    p.q.normalize();
    out->push_back(p);
    return true;
  }, err);
}

bool read_nlos_csv(const std::string& path, std::vector<NlosTruthRow>* out, ParseError* err) {
  out->clear();
  int col_kind = -1;
  std::ifstream probe(path);
  std::string header;
  if (probe && std::getline(probe, header)) {
    const std::vector<std::string> h = split(strip(header), ',');
    for (std::size_t k = 0; k < h.size(); ++k)
      if (strip(h[k]) == "kind") col_kind = static_cast<int>(k);
  }
  const bool ok = for_each_row(path, ',', "t", [&](const std::vector<std::string>& w, long no) {
    NlosTruthRow r;
    if (!real_at(w, 0, path, no, "t", &r.t_s, err)) return false;
    if (w.size() < 3) return fail(err, path, no, "sat", "missing");
    if (!parse_sat_id(w[1].c_str(), static_cast<int>(w[1].size()), &r.sat) || !r.sat.valid())
      return fail(err, path, no, "sat", "not a RINEX 3 satellite id: " + w[1]);
    long los = 0;
    if (!parse_int(w[2], &los) || los < -1 || los > 1) return fail(err, path, no, "los", "must be 1, 0 or -1");
    r.los = static_cast<int>(los);
    if (w.size() > 3 && !w[3].empty()) {
      if (!real_at(w, 3, path, no, "delay_m", &r.delay_m, err)) return false;
      r.has_delay = true;
    }
    if (col_kind >= 0 && static_cast<std::size_t>(col_kind) < w.size()) r.kind = w[static_cast<std::size_t>(col_kind)];
    out->push_back(r);
    return true;
  }, err);
  if (!ok) return false;
  std::stable_sort(out->begin(), out->end(), [](const NlosTruthRow& a, const NlosTruthRow& b) {
    if (a.t_s != b.t_s) return a.t_s < b.t_s;
    return a.sat.index() < b.sat.index();
  });
  return true;
}

}  // namespace skyray::ports
