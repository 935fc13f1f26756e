#include "ports/report/eval_figures.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>

#include "core/geo/wgs84.hpp"
#include "core/gnss/sat_id.hpp"
#include "ports/common/fixed_fields.hpp"
#include "ports/common/parse_error.hpp"
#include "ports/dataset/dataset_config.hpp"
#include "ports/io/track_readers.hpp"
#include "ports/lidar_io/sensor_track_readers.hpp"
#include "ports/report/svg_skyplot.hpp"
#include "ports/report/svg_top_view.hpp"

namespace skyray::ports {
namespace {

long long time_key(double t_s) { return std::llround(t_s * 1000.0); }

// The single-epoch top view's extent around the antenna: the street and the
// facades across it out to the distances reflectors are found at.
constexpr double kFocusHalfWidth_m = 80.0, kFocusHalfHeight_m = 60.0;

/// Calls row(fields, line_no) for each data line of a CSV whose header starts
/// with `header`. False with "path:line: ..." when the header does not match,
/// a row is short, or row() refuses it. A missing file: *exists = false, true.
bool for_each_row(const std::string& path, const std::string& header, std::size_t min_fields, bool* exists,
                  const std::function<bool(const std::vector<std::string>&, std::string*)>& row, std::string* err) {
  std::ifstream f(path);
  *exists = static_cast<bool>(f);
  if (!f) return true;
  std::string line;
  long no = 0;
  while (std::getline(f, line)) {
    ++no;
    if (no == 1) {
      if (line.compare(0, header.size(), header) != 0) {
        *err = path + ":1: expected header starting '" + header + "'";
        return false;
      }
      continue;
    }
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> w = split_csv(line);
    std::string why;
    if (w.size() < min_fields) why = "expected " + std::to_string(min_fields) + " columns";
    else if (!row(w, &why) && why.empty()) why = "malformed row";
    if (!why.empty()) {
      *err = path + ":" + std::to_string(no) + ": " + why;
      return false;
    }
  }
  if (no == 0) {
    *err = path + ": empty file (expected header '" + header + "')";
    return false;
  }
  return true;
}

bool real_field(const std::vector<std::string>& w, std::size_t i, const char* name, double* v, std::string* why) {
  if (parse_real(w[i], v) && !is_blank(w[i]) && std::isfinite(*v)) return true;
  *why = std::string("field '") + name + "': not a finite number";
  return false;
}

struct SatRow {
  double t_s;
  std::string sat, cls;
  double az_deg, el_deg;
  int truth_nlos;
};

class EnuFrame {
 public:
  explicit EnuFrame(const TrackPoint& o)
      : origin_{o.lat_deg * kDegToRad, o.lon_deg * kDegToRad, o.height_m} {}
  Eigen::Vector3d of(double lat_deg, double lon_deg, double h_m) const {
    return ecef_to_enu(geodetic_to_ecef(Geodetic{lat_deg * kDegToRad, lon_deg * kDegToRad, h_m}), origin_);
  }

 private:
  Geodetic origin_;
};

/// Fixes of one method CSV (`t,lat_deg,lon_deg,height_m,n_sat,hdop,status`), status ok only.
bool read_fixes(const std::string& path, const std::string& name, const EnuFrame& enu, TopViewTrack* out,
                std::vector<double>* t_s, std::string* err) {
  out->name = name;
  bool exists = false;
  return for_each_row(
      path, "t,lat_deg,lon_deg", 7, &exists,
      [&](const std::vector<std::string>& w, std::string* why) {
        if (w[6] != "ok") return true;
        double t = 0, lat = 0, lon = 0, h = 0;
        if (!real_field(w, 0, "t", &t, why) || !real_field(w, 1, "lat_deg", &lat, why) ||
            !real_field(w, 2, "lon_deg", &lon, why) || !real_field(w, 3, "height_m", &h, why))
          return false;
        const Eigen::Vector3d e = enu.of(lat, lon, h);
        t_s->push_back(t);
        out->east_m.push_back(e.x());
        out->north_m.push_back(e.y());
        return true;
      },
      err);
}

/// The automatic choice of FigureOptions::skyplot_t_s from the epochs' class counts.
/// *focus: the epoch of the single-epoch top view (the most corrected
/// satellites, else the most de-weighted, else the one at a third).
std::vector<double> choose_epochs(const std::map<long long, std::vector<SatRow>>& epochs, double* focus) {
  std::vector<double> t;
  if (epochs.empty()) return t;
  long long best_c = -1, best_d = -1;
  double t_c = 0, t_d = 0;
  for (const auto& [k, rows] : epochs) {
    long long c = 0, d = 0;
    for (const SatRow& r : rows) c += r.cls == "NLOS_CORRECTED", d += r.cls == "NLOS_DEWEIGHTED";
    if (c > best_c) best_c = c, t_c = rows[0].t_s;
    if (d > best_d) best_d = d, t_d = rows[0].t_s;
  }
  if (best_c > 0) t.push_back(t_c);
  if (best_d > 0) t.push_back(t_d);
  const double t0 = epochs.begin()->second[0].t_s, t1 = epochs.rbegin()->second[0].t_s;
  for (double f : {1.0 / 3.0, 2.0 / 3.0}) {
    const auto it = epochs.lower_bound(time_key(t0 + f * (t1 - t0)));
    t.push_back((it == epochs.end() ? epochs.rbegin()->second : it->second)[0].t_s);
  }
  *focus = t[0];
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

bool write_text(const std::string& path, const std::string& text, std::string* err) {
  std::ofstream f(path);
  if (!f || !(f << text)) {
    *err = path + ": cannot write";
    return false;
  }
  return true;
}

}  // namespace

bool write_figures(const std::string& dataset_dir, const std::string& run_dir, const std::string& report_dir,
                   const FigureOptions& opt, FigureSummary* summary, std::string* err) {
  *summary = FigureSummary();
  ParseError pe;
  DatasetConfig cfg;
  std::vector<TrackPoint> truth;
  if (!load_dataset_config(dataset_dir, false, &cfg, &pe) || cfg.truth.empty() ||
      !read_truth_csv(cfg.truth, 0, &truth, &pe)) {
    *err = pe.set ? pe.to_string() : cfg.root + "/dataset.yaml: field 'truth': the figures need a ground truth";
    return false;
  }
  if (truth.empty()) {
    *err = cfg.truth + ": no truth rows";
    return false;
  }
  std::map<std::pair<long long, int>, int> labels;  // (time key, sat) -> 1 NLOS, 0 LOS
  if (!cfg.nlos_truth.empty()) {
    std::vector<NlosTruthRow> rows;
    if (!read_nlos_csv(cfg.nlos_truth, &rows, &pe)) {
      *err = pe.to_string();
      return false;
    }
    for (const NlosTruthRow& r : rows)
      if (r.los >= 0) labels[{time_key(r.t_s), r.sat.index()}] = r.los == 0 ? 1 : 0;
  }
  const EnuFrame enu(truth[0]);
  const auto anchor = [&](double t_s, Eigen::Vector3d* e) {
    const TrackPoint* p = nearest(truth, t_s, 0.5);
    if (p == nullptr) return false;
    *e = enu.of(p->lat_deg, p->lon_deg, p->height_m);
    return true;
  };

  // Skyplot: sats.csv grouped by epoch.
  std::map<long long, std::vector<SatRow>> epochs;
  bool exists = false;
  if (!for_each_row(
          run_dir + "/sats.csv", "t,sat,az_deg,el_deg,cn0_dbhz,class", 8, &exists,
          [&](const std::vector<std::string>& w, std::string* why) {
            SatRow r{0, w[1], w[5], 0, 0, -1};
            SatId id;
            if (!real_field(w, 0, "t", &r.t_s, why)) return false;
            if (!parse_sat_id(w[1].c_str(), static_cast<int>(w[1].size()), &id)) {
              *why = "field 'sat': not a satellite id";
              return false;
            }
            if (r.cls == "BELOW_MASK" || r.cls == "NO_EPHEMERIS") return true;
            if (!real_field(w, 2, "az_deg", &r.az_deg, why) || !real_field(w, 3, "el_deg", &r.el_deg, why)) return false;
            const auto l = labels.find({time_key(r.t_s), id.index()});
            if (l != labels.end()) r.truth_nlos = l->second;
            epochs[time_key(r.t_s)].push_back(r);
            return true;
          },
          err))
    return false;
  if (!epochs.empty()) {
    std::vector<double> chosen;
    if (opt.skyplot_t_s.empty()) {
      chosen = choose_epochs(epochs, &summary->focus_t_s);
    } else {
      for (double t : opt.skyplot_t_s) {
        const auto it = epochs.lower_bound(time_key(t - 0.5));
        if (it == epochs.end() || std::fabs(it->second[0].t_s - t) > 0.5) {
          char b[96];
          std::snprintf(b, sizeof b, "--skyplot-t %.3f: no epoch in sats.csv within 0.5 s", t);
          *err = b;
          return false;
        }
        chosen.push_back(it->second[0].t_s);
      }
      summary->focus_t_s = chosen[0];
    }
    const double t0 = epochs.begin()->second[0].t_s;
    std::vector<SkyplotPanel> panels;
    for (double t : chosen) {
      SkyplotPanel p;
      int los = 0, cor = 0, dew = 0;
      for (const SatRow& r : epochs[time_key(t)]) {
        p.sats.push_back(SkyplotSat{r.sat, r.az_deg, r.el_deg, r.cls, r.truth_nlos});
        los += r.cls == "LOS" || r.cls == "LOS_DEFAULT", cor += r.cls == "NLOS_CORRECTED", dew += r.cls == "NLOS_DEWEIGHTED";
      }
      char b[128];
      std::snprintf(b, sizeof b, "t0 + %.0f s: %d LOS, %d corrected, %d de-weighted", t - t0, los, cor, dew);
      p.title = b;
      panels.push_back(p);
    }
    if (!write_text(report_dir + "/skyplot.svg", svg_skyplot("Skyplots of chosen epochs (" + cfg.name + ")", panels), err))
      return false;
    summary->skyplot = true;
    summary->skyplot_t_s = chosen;
  }

  // Top view.
  std::vector<TopViewCell> cells;
  std::vector<long long> cell_t;  // time key of each cell's snapshot
  if (!for_each_row(
          run_dir + "/map_top.csv", "t,east_m,north_m,top_m", 4, &exists,
          [&](const std::vector<std::string>& w, std::string* why) {
            double t = 0, e = 0, n = 0, top = 0;
            if (!real_field(w, 0, "t", &t, why) || !real_field(w, 1, "east_m", &e, why) ||
                !real_field(w, 2, "north_m", &n, why) || !real_field(w, 3, "top_m", &top, why))
              return false;
            Eigen::Vector3d a;
            if (!anchor(t, &a)) return true;  // no truth at that epoch: nowhere to put it
            cells.push_back(TopViewCell{a.x() + e, a.y() + n, top});
            cell_t.push_back(time_key(t));
            return true;
          },
          err))
    return false;
  std::vector<TopViewReflector> reflectors;
  std::vector<long long> reflector_t;
  if (!for_each_row(
          run_dir + "/reflectors.csv", "t,sat,east_m,north_m,up_m,delay_m,class,wall", 8, &exists,
          [&](const std::vector<std::string>& w, std::string* why) {
            double t = 0, e = 0, n = 0;
            if (!real_field(w, 0, "t", &t, why) || !real_field(w, 2, "east_m", &e, why) ||
                !real_field(w, 3, "north_m", &n, why))
              return false;
            if (w[7] != "seen" && w[7] != "extended") {
              *why = "field 'wall': expected seen or extended";
              return false;
            }
            Eigen::Vector3d a;
            if (!anchor(t, &a)) return true;
            reflectors.push_back(TopViewReflector{a.x() + e, a.y() + n, a.x(), a.y(), w[7] == "extended",
                                                  w[6] == "NLOS_CORRECTED"});
            reflector_t.push_back(time_key(t));
            return true;
          },
          err))
    return false;
  std::vector<TopViewTrack> tracks(1);
  tracks[0].name = "truth";
  tracks[0].line = true;
  for (const TrackPoint& p : truth) {
    const Eigen::Vector3d e = enu.of(p.lat_deg, p.lon_deg, p.height_m);
    tracks[0].east_m.push_back(e.x());
    tracks[0].north_m.push_back(e.y());
  }
  std::vector<TopViewTrack> focus_tracks(1, tracks[0]);
  for (const char* m : {"wls", "cr-wls"}) {
    TopViewTrack tr;
    std::vector<double> t_fix;
    if (!read_fixes(run_dir + "/" + m + ".csv", std::string(m) + " fixes", enu, &tr, &t_fix, err)) return false;
    if (tr.east_m.empty()) continue;
    tracks.push_back(tr);
    // The focus epoch's fix alone, drawn large.
    TopViewTrack one;
    one.name = std::string(m) + " fix";
    one.dot_px = 5.0;
    for (std::size_t i = 0; i < t_fix.size(); ++i)
      if (time_key(t_fix[i]) == time_key(summary->focus_t_s)) {
        one.east_m.push_back(tr.east_m[i]);
        one.north_m.push_back(tr.north_m[i]);
      }
    focus_tracks.push_back(one);
  }
  TopViewSpec spec;
  spec.title = "Top view: the map, the trajectory and the reflectors found (" + cfg.name + ")";
  if (!write_text(report_dir + "/topview.svg", svg_top_view(spec, cells, tracks, reflectors), err)) return false;
  summary->top_view = true;
  // One epoch up close: the window's snapshot nearest to it, its reflectors,
  // and where WLS and CR-WLS put the antenna.
  Eigen::Vector3d focus_at;
  if (summary->skyplot && anchor(summary->focus_t_s, &focus_at)) {
    const long long fk = time_key(summary->focus_t_s);
    long long snap = -1;
    for (long long k : cell_t)
      if (snap < 0 || std::llabs(k - fk) < std::llabs(snap - fk)) snap = k;
    std::vector<TopViewCell> fc;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (cell_t[i] == snap) fc.push_back(cells[i]);
    std::vector<TopViewReflector> fr;
    for (std::size_t i = 0; i < reflectors.size(); ++i)
      if (reflector_t[i] == fk) fr.push_back(reflectors[i]);
    TopViewSpec fs;
    fs.cell_m = 1.0;
    fs.has_box = true;
    fs.east0_m = focus_at.x() - kFocusHalfWidth_m, fs.east1_m = focus_at.x() + kFocusHalfWidth_m;
    fs.north0_m = focus_at.y() - kFocusHalfHeight_m, fs.north1_m = focus_at.y() + kFocusHalfHeight_m;
    char b[160];
    std::snprintf(b, sizeof b, "One epoch, t0 + %.0f s: the window (snapshot at t0 + %.0f s), %zu reflectors, the fixes",
                  summary->focus_t_s - epochs.begin()->second[0].t_s,
                  static_cast<double>(snap < 0 ? fk : snap) / 1000.0 - epochs.begin()->second[0].t_s, fr.size());
    fs.title = b;
    if (!write_text(report_dir + "/topview_epoch.svg", svg_top_view(fs, fc, focus_tracks, fr), err)) return false;
    summary->focus_view = true;
  }
  summary->reflectors = static_cast<long long>(reflectors.size());
  summary->map_cells = static_cast<long long>(cells.size());
  return true;
}

}  // namespace skyray::ports
