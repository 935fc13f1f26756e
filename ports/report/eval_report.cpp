#include "ports/report/eval_report.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "ports/common/fixed_fields.hpp"
#include "ports/dataset/dataset_config.hpp"
#include "ports/io/error_stats.hpp"
#include "ports/io/track_readers.hpp"
#include "ports/lidar_io/sensor_track_readers.hpp"
#include "ports/report/svg_plot.hpp"

namespace skyray::ports {
namespace {

/// One satellite-epoch's verdict against its truth label, into an elevation bin.
void score_verdict(bool true_nlos, bool est_nlos, ElevationBinScore* bin) {
  if (true_nlos) {
    ++bin->true_nlos;
    if (est_nlos) ++bin->detected;
  } else {
    ++bin->true_los;
    if (est_nlos) ++bin->false_alarms;
  }
}

const char* kMethods[] = {"wls", "wls-ne", "r-wls", "cr-wls"};

bool file_exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

/// Key of a (time, satellite) pair: time rounded to 1 ms.
long long time_key(double t_s) { return std::llround(t_s * 1000.0); }

bool score_method(const std::string& path, const std::string& method, const std::vector<TrackPoint>& truth,
                  MethodScore* s, std::string* err) {
  std::ifstream f(path);
  std::string line;
  long no = 0;
  s->method = method;
  std::vector<double> errors;
  while (std::getline(f, line)) {
    ++no;
    if (no == 1) continue;
    const std::vector<std::string> w = split_csv(line);
    if (w.size() < 7) {
      *err = path + ":" + std::to_string(no) + ": field 'status': expected 7 columns";
      return false;
    }
    ++s->epochs;
    if (w[6] != "ok") continue;
    ++s->solved;
    double t = 0, lat = 0, lon = 0, h = 0;
    if (!parse_real(w[0], &t) || !parse_real(w[1], &lat) || !parse_real(w[2], &lon) || !parse_real(w[3], &h)) {
      *err = path + ":" + std::to_string(no) + ": field 't/lat/lon/h': not a number";
      return false;
    }
    const TrackPoint* tp = nearest(truth, t, 0.5);
    if (tp == nullptr) continue;
    ++s->with_truth;
    const double e = horizontal_error_m(tp->lat_deg, tp->lon_deg, tp->height_m, lat, lon, h);
    s->t_s.push_back(t);
    s->err_m.push_back(e);
  }
  const ErrorStats st = summarize(s->err_m);
  s->mean_m = st.mean;
  s->std_m = st.std;
  s->max_m = st.max;
  s->median_m = st.median;
  s->p95_m = st.p95;
  s->availability = s->epochs > 0 ? static_cast<double>(s->solved) / s->epochs : 0.0;
  return true;
}

/// sim/nlos_observed.csv `t,sat,observed,...` (written by skyray sim): (time key, sat) -> observed.
bool read_observed_labels(const std::string& path, std::map<std::pair<long long, int>, bool>* out, std::string* err) {
  std::ifstream f(path);
  if (!f) {
    *err = path + ": cannot open";
    return false;
  }
  std::string line;
  long no = 0;
  while (std::getline(f, line)) {
    ++no;
    const std::vector<std::string> w = split_csv(line);
    if (no == 1) {
      if (w.size() < 3 || w[0] != "t" || w[1] != "sat" || w[2] != "observed") {
        *err = path + ":1: expected header starting 't,sat,observed'";
        return false;
      }
      continue;
    }
    if (line.empty()) continue;
    double t = 0;
    SatId sat;
    if (w.size() < 3 || !parse_real(w[0], &t) || !parse_sat_id(w[1].c_str(), static_cast<int>(w[1].size()), &sat) ||
        (w[2] != "0" && w[2] != "1")) {
      *err = path + ":" + std::to_string(no) + ": expected 't,sat,observed' with observed 0 or 1";
      return false;
    }
    (*out)[{time_key(t), sat.index()}] = w[2] == "1";
  }
  if (no == 0) {
    *err = path + ": empty file (expected header 't,sat,observed')";
    return false;
  }
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

bool evaluate_run(const std::string& dataset_dir, const std::string& run_dir, EvalResult* out, std::string* err) {
  *out = EvalResult();
  ParseError pe;
  DatasetConfig cfg;
  if (!load_dataset_config(dataset_dir, false, &cfg, &pe)) {
    *err = pe.to_string();
    return false;
  }
  if (cfg.truth.empty()) {
    *err = cfg.root + "/dataset.yaml: field 'truth': skyray eval needs a ground truth";
    return false;
  }
  std::vector<TrackPoint> truth;
  if (!read_truth_csv(cfg.truth, 0, &truth, &pe)) {
    *err = pe.to_string();
    return false;
  }
  for (const char* m : kMethods) {
    const std::string p = run_dir + "/" + m + ".csv";
    if (!file_exists(p)) continue;
    MethodScore s;
    if (!score_method(p, m, truth, &s, err)) return false;
    out->methods.push_back(s);
  }
  if (out->methods.empty()) {
    *err = run_dir + ": no method CSV (wls.csv, wls-ne.csv, r-wls.csv, cr-wls.csv)";
    return false;
  }
  for (int b = 0; b < 3; ++b) {
    out->bins[b].lo_deg = 30.0 * b;
    out->bins[b].hi_deg = 30.0 * (b + 1);
  }
  if (cfg.nlos_truth.empty() || !file_exists(run_dir + "/sats.csv")) return true;
  std::vector<NlosTruthRow> rows;
  if (!read_nlos_csv(cfg.nlos_truth, &rows, &pe)) {
    *err = pe.to_string();
    return false;
  }
  std::map<std::pair<long long, int>, const NlosTruthRow*> by_key;
  for (const NlosTruthRow& r : rows) by_key[{time_key(r.t_s), r.sat.index()}] = &r;
  // Verdicts that came from the CR-WLS residual test rather than the map.
  std::map<std::pair<long long, int>, bool> residual_only;
  // ... and the map's NLOS verdicts the residual test turned LOS.
  std::map<std::pair<long long, int>, bool> map_only;
  {
    std::ifstream sf(run_dir + "/sats_source.csv");
    std::string sl;
    if (sf) {
      out->has_map_bins = true;
      std::getline(sf, sl);
      while (std::getline(sf, sl)) {
        const std::vector<std::string> w = split_csv(sl);
        double t = 0;
        SatId sat;
        if (w.size() < 3 || !parse_real(w[0], &t) || !parse_sat_id(w[1].c_str(), static_cast<int>(w[1].size()), &sat))
          continue;
        if (w[2] == "residual") residual_only[{time_key(t), sat.index()}] = true;
        if (w[2] == "cleared") map_only[{time_key(t), sat.index()}] = true;
      }
    }
  }
  for (int b = 0; b < 3; ++b) {
    for (ElevationBinScore* e : {&out->map_bins[b], &out->observed_bins[b], &out->observed_map_bins[b]}) {
      e->lo_deg = 30.0 * b;
      e->hi_deg = 30.0 * (b + 1);
    }
  }
  std::map<std::pair<long long, int>, bool> observed;
  const std::string observed_path = cfg.root + "/sim/nlos_observed.csv";
  if (file_exists(observed_path)) {
    if (!read_observed_labels(observed_path, &observed, err)) return false;
    out->has_observed = true;
  }
  std::ifstream f(run_dir + "/sats.csv");
  std::string line;
  long no = 0;
  std::vector<double> delay_err;
  while (std::getline(f, line)) {
    ++no;
    if (no == 1) continue;
    const std::vector<std::string> w = split_csv(line);
    if (w.size() < 8) {
      *err = run_dir + "/sats.csv:" + std::to_string(no) + ": expected 8 columns";
      return false;
    }
    const std::string& cls = w[5];
    if (cls == "BELOW_MASK" || cls == "NO_EPHEMERIS") continue;
    double t = 0, el = 0;
    SatId sat;
    if (!parse_real(w[0], &t) || !parse_real(w[3], &el) ||
        !parse_sat_id(w[1].c_str(), static_cast<int>(w[1].size()), &sat)) {
      *err = run_dir + "/sats.csv:" + std::to_string(no) + ": field 't/sat/el_deg' malformed";
      return false;
    }
    const auto it = by_key.find({time_key(t), sat.index()});
    if (it == by_key.end() || it->second->los < 0) continue;
    ++out->matched_sats;
    const bool est_nlos = cls == "NLOS_CORRECTED" || cls == "NLOS_DEWEIGHTED";
    const bool true_nlos = it->second->los == 0;
    const int b = el < 30.0 ? 0 : el < 60.0 ? 1 : 2;
    score_verdict(true_nlos, est_nlos, &out->bins[b]);
    const bool map_nlos = (est_nlos && residual_only.find({time_key(t), sat.index()}) == residual_only.end()) ||
                          (!est_nlos && map_only.find({time_key(t), sat.index()}) != map_only.end());
    score_verdict(true_nlos, map_nlos, &out->map_bins[b]);
    if (true_nlos && out->has_observed) {
      const auto ob = observed.find({time_key(t), sat.index()});
      if (ob != observed.end() && ob->second) {
        score_verdict(true, est_nlos, &out->observed_bins[b]);
        score_verdict(true, map_nlos, &out->observed_map_bins[b]);
      } else {
        ++out->nlos_labelled_unobserved;
      }
    }
    double est = 0;
    if (cls == "NLOS_CORRECTED" && true_nlos && it->second->has_delay && it->second->delay_m > 0.0 &&
        parse_real(w[6], &est)) {
      out->delay_true_m.push_back(it->second->delay_m);
      out->delay_est_m.push_back(est);
      delay_err.push_back(est - it->second->delay_m);
    }
  }
  out->delay_pairs = static_cast<long long>(delay_err.size());
  if (!delay_err.empty()) {
    out->delay_err_median_m = median(delay_err);
    double sum = 0;
    std::vector<double> abs_err;
    for (double e : delay_err) {
      sum += e;
      abs_err.push_back(std::fabs(e));
    }
    out->delay_err_mean_m = sum / static_cast<double>(delay_err.size());
    out->delay_abs_err_median_m = median(abs_err);
  }
  return true;
}

bool write_report(const EvalResult& r, const std::string& dir, std::string* err) {
  mkdir(dir.c_str(), 0755);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream f(dir + "/" + name);
    if (!f) {
      *err = dir + "/" + name + ": cannot write";
      return false;
    }
    f << text;
    return true;
  };
  char b[512];
  std::string md = "# skyray evaluation\n\n## 2D error per method\n\n"
                   "| method | epochs | solved | with truth | mean [m] | std [m] | median [m] | p95 [m] | max [m] | availability |\n"
                   "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::string js = "{\n  \"methods\": {\n";
  for (std::size_t k = 0; k < r.methods.size(); ++k) {
    const MethodScore& m = r.methods[k];
    std::snprintf(b, sizeof b, "| %s | %d | %d | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f %% |\n", m.method.c_str(),
                  m.epochs, m.solved, m.with_truth, m.mean_m, m.std_m, m.median_m, m.p95_m, m.max_m,
                  100.0 * m.availability);
    md += b;
    std::snprintf(b, sizeof b,
                  "    \"%s\": {\"epochs\": %d, \"solved\": %d, \"with_truth\": %d, \"mean_2d_m\": %.4f, \"std_2d_m\": %.4f, "
                  "\"median_2d_m\": %.4f, \"p95_2d_m\": %.4f, \"max_2d_m\": %.4f, \"availability\": %.4f}%s\n",
                  m.method.c_str(), m.epochs, m.solved, m.with_truth, m.mean_m, m.std_m, m.median_m, m.p95_m, m.max_m,
                  m.availability, k + 1 < r.methods.size() ? "," : "");
    js += b;
  }
  const char* table_head =
      "| elevation | true NLOS | detected | detection rate | true LOS | false alarms | false-alarm rate |\n"
      "|---|---:|---:|---:|---:|---:|---:|\n";
  // One markdown table and one JSON array of the three elevation bins.
  const auto add_bins = [&](const ElevationBinScore* bins) {
    for (int k = 0; k < 3; ++k) {
      const ElevationBinScore& e = bins[k];
      std::snprintf(b, sizeof b, "| %.0f-%.0f deg | %lld | %lld | %.1f %% | %lld | %lld | %.1f %% |\n", e.lo_deg,
                    e.hi_deg, e.true_nlos, e.detected, 100.0 * e.detection_rate(), e.true_los, e.false_alarms,
                    100.0 * e.false_alarm_rate());
      md += b;
      std::snprintf(b, sizeof b,
                    "    {\"lo_deg\": %.0f, \"hi_deg\": %.0f, \"true_nlos\": %lld, \"detected\": %lld, \"detection_rate\": %.4f, "
                    "\"true_los\": %lld, \"false_alarms\": %lld, \"false_alarm_rate\": %.4f}%s\n",
                    e.lo_deg, e.hi_deg, e.true_nlos, e.detected, e.detection_rate(), e.true_los, e.false_alarms,
                    e.false_alarm_rate(), k < 2 ? "," : "");
      js += b;
    }
  };
  js += "  },\n  \"nlos_detection\": [\n";
  md += std::string("\n## NLOS detection by elevation (against nlos.csv)\n\n") + table_head;
  add_bins(r.bins);
  js += "  ],\n  \"nlos_detection_map\": [\n";
  if (r.has_map_bins) {
    md += std::string("\nBy the LiDAR map alone (the CR-WLS residual tests' de-weightings counted as LOS, their clearings as NLOS):\n\n") +
          table_head;
    add_bins(r.map_bins);
  }
  js += "  ],\n  \"nlos_detection_observed\": [\n";
  if (r.has_observed) {
    md += "\n## NLOS blocked inside the space the LiDAR observed (sim/nlos_observed.csv)\n\n"
          "| elevation | NLOS blocked in observed space | detected | detection rate | by the map alone |\n"
          "|---|---:|---:|---:|---:|\n";
    long long n = 0, d = 0, dm = 0;
    for (int k = 0; k < 3; ++k) {
      const ElevationBinScore& e = r.observed_bins[k];
      const ElevationBinScore& m = r.observed_map_bins[k];
      n += e.true_nlos, d += e.detected, dm += m.detected;
      std::snprintf(b, sizeof b, "| %.0f-%.0f deg | %lld | %lld | %.1f %% | %.1f %% |\n", e.lo_deg, e.hi_deg, e.true_nlos,
                    e.detected, 100.0 * e.detection_rate(), 100.0 * m.detection_rate());
      md += b;
      std::snprintf(b, sizeof b,
                    "    {\"lo_deg\": %.0f, \"hi_deg\": %.0f, \"true_nlos\": %lld, \"detected\": %lld, \"detection_rate\": %.4f, "
                    "\"detected_map\": %lld, \"detection_rate_map\": %.4f}%s\n",
                    e.lo_deg, e.hi_deg, e.true_nlos, e.detected, e.detection_rate(), m.detected, m.detection_rate(),
                    k < 2 ? "," : "");
      js += b;
    }
    std::snprintf(b, sizeof b, "| all | %lld | %lld | %.1f %% | %.1f %% |\n\nNLOS blocked outside it (above the top beam, beyond range or hidden): %lld.\n",
                  n, d, n > 0 ? 100.0 * static_cast<double>(d) / static_cast<double>(n) : 0.0,
                  n > 0 ? 100.0 * static_cast<double>(dm) / static_cast<double>(n) : 0.0, r.nlos_labelled_unobserved);
    md += b;
  }
  std::snprintf(b, sizeof b,
                "\nSatellite-epochs matched to a truth label: %lld.\n\n## NLOS delay (NLOS_CORRECTED vs true reflected delay)\n\n"
                "pairs %lld; median error (est - true) %.2f m; mean error %.2f m; median |error| %.2f m.\n",
                r.matched_sats, r.delay_pairs, r.delay_err_median_m, r.delay_err_mean_m, r.delay_abs_err_median_m);
  md += b;
  md += "\nFigures: error_2d.svg (2D error over time), error_cdf.svg (CDF), delay.svg (estimated vs true delay), "
        "skyplot.svg (chosen epochs by class), topview.svg (the map, the trajectory and the reflectors found).\n";
  std::snprintf(b, sizeof b,
                "  ],\n  \"matched_sats\": %lld,\n  \"delay\": {\"pairs\": %lld, \"median_error_m\": %.4f, \"mean_error_m\": %.4f, "
                "\"median_abs_error_m\": %.4f}\n}\n",
                r.matched_sats, r.delay_pairs, r.delay_err_median_m, r.delay_err_mean_m, r.delay_abs_err_median_m);
  js += b;
  std::vector<PlotSeries> over_time, cdf;
  double t0 = r.methods.empty() || r.methods[0].t_s.empty() ? 0.0 : r.methods[0].t_s[0];
  for (const MethodScore& m : r.methods) {
    PlotSeries s;
    s.name = m.method;
    for (std::size_t i = 0; i < m.t_s.size(); ++i) {
      s.x.push_back(m.t_s[i] - t0);
      s.y.push_back(m.err_m[i]);
    }
    over_time.push_back(s);
    cdf.push_back(cdf_series(m.method, m.err_m));
  }
  PlotSeries delay;
  delay.name = "est vs true";
  std::vector<std::size_t> order(r.delay_true_m.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return r.delay_true_m[a] < r.delay_true_m[c]; });
  PlotSeries ideal;
  ideal.name = "ideal";
  for (std::size_t i : order) {
    delay.x.push_back(r.delay_true_m[i]);
    delay.y.push_back(r.delay_est_m[i]);
    ideal.x.push_back(r.delay_true_m[i]);
    ideal.y.push_back(r.delay_true_m[i]);
  }
  return write("report.md", md) && write("report.json", js) &&
         write("error_2d.svg", svg_line_plot({"2D error over time", "time since first fix [s]", "2D error [m]"}, over_time)) &&
         write("error_cdf.svg", svg_line_plot({"CDF of 2D error", "2D error [m]", "fraction of epochs"}, cdf)) &&
         write("delay.svg", svg_line_plot({"NLOS delay: estimated vs true (sorted by true)", "true delay [m]", "delay [m]"},
                                          {ideal, delay}));
}

}  // namespace skyray::ports
