#include "ports/dataset/dataset_config.hpp"

#include <yaml-cpp/yaml.h>

#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace skyray::ports {
namespace {

// yaml-cpp is used on the host because it is a well-kept parser; its
// exceptions stay inside this file and become ParseErrors with line numbers.
struct Ctx {
  const std::string& name;
  const std::string& root;
  bool strict;
  DatasetConfig* cfg;
  ParseError* err;
};

long line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string resolve(const Ctx& c, const std::string& rel) {
  if (!rel.empty() && rel[0] == '/') return rel;
  return c.root + "/" + rel;
}

bool get_string(const Ctx& c, const YAML::Node& n, const std::string& field, std::string* out) {
  if (!n.IsScalar()) return fail(c.err, c.name, line_of(n), field, "expected a text value");
  *out = n.as<std::string>();
  if (out->empty()) return fail(c.err, c.name, line_of(n), field, "empty value");
  return true;
}

bool get_number(const Ctx& c, const YAML::Node& n, const std::string& field, double* out) {
  if (!n.IsScalar()) return fail(c.err, c.name, line_of(n), field, "expected a number");
  try {
    *out = n.as<double>();
  } catch (const YAML::Exception&) {
    return fail(c.err, c.name, line_of(n), field, "not a number: '" + n.Scalar() + "'");
  }
  if (!std::isfinite(*out)) return fail(c.err, c.name, line_of(n), field, "not a finite number");
  return true;
}

template <std::size_t N>
bool get_vector(const Ctx& c, const YAML::Node& n, const std::string& field, std::array<double, N>* out) {
  if (!n.IsSequence() || n.size() != N)
    return fail(c.err, c.name, line_of(n), field, "expected a list of " + std::to_string(N) + " numbers");
  for (std::size_t i = 0; i < N; ++i)
    if (!get_number(c, n[i], field, &(*out)[i])) return false;
  return true;
}

/// The raw-stream keys name files the loader checks for (a missing log is
/// better reported here, with its line, than by the reader later).
bool check_file(const Ctx& c, const YAML::Node& n, const std::string& field, const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    return fail(c.err, c.name, line_of(n), field, "file not found: " + path);
  return true;
}

bool check_keys(const Ctx& c, const YAML::Node& map, const std::string& where, const std::set<std::string>& known) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (known.count(k) != 0) continue;
    const std::string msg = "unknown key '" + (where.empty() ? k : where + "." + k) + "'";
    if (c.strict) return fail(c.err, c.name, line_of(kv.first), k, msg);
    c.cfg->warnings.push_back(c.name + ":" + std::to_string(line_of(kv.first)) + ": " + msg);
  }
  return true;
}

bool parse(const Ctx& c, const YAML::Node& doc) {
  DatasetConfig& cfg = *c.cfg;
  if (!doc.IsMap()) return fail(c.err, c.name, line_of(doc), "", "dataset.yaml must be a mapping");
  if (!check_keys(c, doc, "", {"format", "name", "enu_origin", "gnss", "lidar", "attitude", "xsens", "odometry",
                               "extrinsics", "truth", "nlos_truth"}))
    return false;
  std::string format;
  if (!doc["format"]) return fail(c.err, c.name, 1, "format", "missing (expected skyray-dataset/1)");
  if (!get_string(c, doc["format"], "format", &format)) return false;
  if (format != "skyray-dataset/1")
    return fail(c.err, c.name, line_of(doc["format"]), "format", "unsupported format '" + format + "'");
  if (doc["name"] && !get_string(c, doc["name"], "name", &cfg.name)) return false;
  if (const YAML::Node o = doc["enu_origin"]) {
    if (!o.IsMap()) return fail(c.err, c.name, line_of(o), "enu_origin", "expected {lat_deg, lon_deg, height_m}");
    EnuOrigin e;
    if (!o["lat_deg"] || !o["lon_deg"] || !o["height_m"])
      return fail(c.err, c.name, line_of(o), "enu_origin", "needs lat_deg, lon_deg and height_m");
    if (!get_number(c, o["lat_deg"], "enu_origin.lat_deg", &e.lat_deg) ||
        !get_number(c, o["lon_deg"], "enu_origin.lon_deg", &e.lon_deg) ||
        !get_number(c, o["height_m"], "enu_origin.height_m", &e.height_m))
      return false;
    if (std::fabs(e.lat_deg) > 90.0 || std::fabs(e.lon_deg) > 360.0)
      return fail(c.err, c.name, line_of(o), "enu_origin", "latitude/longitude out of range");
    cfg.enu_origin = e;
  }
  const YAML::Node g = doc["gnss"];
  if (!g || !g.IsMap()) return fail(c.err, c.name, g ? line_of(g) : 1, "gnss", "missing gnss section");
  if (!check_keys(c, g, "gnss", {"obs", "nav", "ubx"})) return false;
  std::string s;
  if (g["obs"]) {
    if (!get_string(c, g["obs"], "gnss.obs", &s)) return false;
    cfg.gnss_obs = resolve(c, s);
  }
  if (const YAML::Node nav = g["nav"]) {
    if (nav.IsScalar()) {
      cfg.gnss_nav.push_back(resolve(c, nav.as<std::string>()));
    } else if (nav.IsSequence()) {
      for (const auto& item : nav) {
        if (!get_string(c, item, "gnss.nav", &s)) return false;
        cfg.gnss_nav.push_back(resolve(c, s));
      }
    } else {
      return fail(c.err, c.name, line_of(nav), "gnss.nav", "expected a file or a list of files");
    }
  }
  if (g["ubx"]) {
    if (!get_string(c, g["ubx"], "gnss.ubx", &s)) return false;
    cfg.gnss_ubx = resolve(c, s);
    // A u-blox log carries its own ephemerides: obs/nav next to it would leave
    // two truths for the same epochs.
    if (g["obs"] || g["nav"])
      return fail(c.err, c.name, line_of(g["ubx"]), "gnss.ubx", "give either ubx or obs + nav, not both");
    if (!check_file(c, g["ubx"], "gnss.ubx", cfg.gnss_ubx)) return false;
  }
  if (cfg.gnss_ubx.empty() && (cfg.gnss_obs.empty() || cfg.gnss_nav.empty()))
    return fail(c.err, c.name, line_of(g), "gnss", "needs obs and nav (or ubx)");
  if (const YAML::Node l = doc["lidar"]) {
    if (!l.IsMap()) return fail(c.err, c.name, line_of(l), "lidar", "expected a mapping");
    if (!check_keys(c, l, "lidar", {"frames", "pcap", "model"})) return false;
    if (l["frames"]) {
      if (!get_string(c, l["frames"], "lidar.frames", &s)) return false;
      cfg.lidar_frames = resolve(c, s);
    }
    if (l["pcap"]) {
      if (!get_string(c, l["pcap"], "lidar.pcap", &s)) return false;
      cfg.lidar_pcap = resolve(c, s);
    }
    if (l["model"]) {
      if (!get_string(c, l["model"], "lidar.model", &cfg.lidar_model)) return false;
      if (cfg.lidar_model != "HDL-32E" && cfg.lidar_model != "VLP-16")
        return fail(c.err, c.name, line_of(l["model"]), "lidar.model", "expected HDL-32E or VLP-16");
    }
    if (l["frames"] && l["pcap"])
      return fail(c.err, c.name, line_of(l["pcap"]), "lidar.pcap", "give either frames or pcap, not both");
    if (!l["frames"] && !l["pcap"]) return fail(c.err, c.name, line_of(l), "lidar", "needs frames or pcap");
    if (l["pcap"]) {
      // The packets do not say reliably which sensor sent them (byte 1205 is
      // wrong in real captures), and the laser table depends on it.
      if (!l["model"]) return fail(c.err, c.name, line_of(l["pcap"]), "lidar.model", "required with lidar.pcap (HDL-32E or VLP-16)");
      if (!check_file(c, l["pcap"], "lidar.pcap", cfg.lidar_pcap)) return false;
    } else if (l["model"]) {
      return fail(c.err, c.name, line_of(l["model"]), "lidar.model", "only used with lidar.pcap");
    }
  }
  const std::pair<const char*, std::string*> files[] = {{"attitude", &cfg.attitude}, {"xsens", &cfg.xsens},
                                                        {"odometry", &cfg.odometry}, {"truth", &cfg.truth},
                                                        {"nlos_truth", &cfg.nlos_truth}};
  for (const auto& [key, dst] : files) {
    if (!doc[key]) continue;
    if (!get_string(c, doc[key], key, &s)) return false;
    *dst = resolve(c, s);
  }
  if (doc["attitude"] && doc["xsens"])
    return fail(c.err, c.name, line_of(doc["xsens"]), "xsens", "give either attitude or xsens, not both");
  if (doc["xsens"] && !check_file(c, doc["xsens"], "xsens", cfg.xsens)) return false;
  if (const YAML::Node x = doc["extrinsics"]) {
    if (!x.IsMap()) return fail(c.err, c.name, line_of(x), "extrinsics", "expected a mapping");
    if (!check_keys(c, x, "extrinsics", {"lidar_to_body", "antenna_in_body_m"})) return false;
    if (const YAML::Node lb = x["lidar_to_body"]) {
      if (!lb.IsMap() || !lb["quat_wxyz"] || !lb["translation_m"])
        return fail(c.err, c.name, line_of(lb), "extrinsics.lidar_to_body", "needs quat_wxyz and translation_m");
      if (!get_vector(c, lb["quat_wxyz"], "extrinsics.lidar_to_body.quat_wxyz", &cfg.extrinsics.lidar_to_body_quat_wxyz) ||
          !get_vector(c, lb["translation_m"], "extrinsics.lidar_to_body.translation_m", &cfg.extrinsics.lidar_in_body_m))
        return false;
      const auto& q = cfg.extrinsics.lidar_to_body_quat_wxyz;
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (std::fabs(norm - 1.0) > 1e-3)
        return fail(c.err, c.name, line_of(lb["quat_wxyz"]), "extrinsics.lidar_to_body.quat_wxyz",
                    "not a unit quaternion (norm " + std::to_string(norm) + ")");
    }
    if (x["antenna_in_body_m"] &&
        !get_vector(c, x["antenna_in_body_m"], "extrinsics.antenna_in_body_m", &cfg.extrinsics.antenna_in_body_m))
      return false;
  }
  return true;
}

}  // namespace

bool parse_dataset_config(const std::string& text, const std::string& name, const std::string& root, bool strict,
                          DatasetConfig* cfg, ParseError* err) {
  *cfg = DatasetConfig{};
  cfg->root = root;
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return fail(err, name, 0, "", "empty file");
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return fail(err, name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax error: " + e.msg);
  }
  const Ctx c{name, root, strict, cfg, err};
  try {
    return parse(c, doc);
  } catch (const YAML::Exception& e) {
    return fail(err, name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "unexpected YAML structure: " + e.msg);
  }
}

bool load_dataset_config(const std::string& dir, bool strict, DatasetConfig* cfg, ParseError* err) {
  const std::string path = dir + "/dataset.yaml";
  std::ifstream in(path);
  if (!in) return fail(err, path, 0, "", "cannot open file (is this a dataset folder?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_dataset_config(ss.str(), path, dir, strict, cfg, err);
}

}  // namespace skyray::ports
