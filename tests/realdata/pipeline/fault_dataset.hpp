// Small, explicit edits of a simulated dataset for the fault tests: a variant
// is a folder with its own dataset.yaml whose paths lead back to the clean
// drive (absolute), except the one file the fault replaces, which is written
// into the variant. Also readers for the run folder's sats.csv and epochs.csv.
// Test code: allocates, uses iostreams.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace skyray::test {

inline std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(f, line);) out.push_back(line);
  return out;
}

inline void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream f(path);
  for (const std::string& l : lines) f << l << '\n';
}

inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> w;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, ',');) w.push_back(x);
  if (!line.empty() && line.back() == ',') w.emplace_back();
  return w;
}

/// Variant `dir` of the dataset in `clean`: dataset.yaml with every relative
/// path made absolute, then `edit_yaml` applied to its lines (may be empty).
inline void make_variant(const std::string& clean, const std::string& dir,
                         const std::function<void(std::vector<std::string>*)>& edit_yaml) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> yaml = read_lines(clean + "/dataset.yaml");
  for (std::string& l : yaml)
    for (const char* folder : {"gnss/", "lidar/", "ahrs/", "odom/", "truth/"})
      for (const char lead : {' ', '['}) {
        const std::string from = std::string(1, lead) + folder, to = std::string(1, lead) + clean + "/" + folder;
        for (std::size_t p = l.find(from); p != std::string::npos; p = l.find(from, p + to.size())) l.replace(p, from.size(), to);
      }
  if (edit_yaml) edit_yaml(&yaml);
  write_lines(dir + "/dataset.yaml", yaml);
}

/// Replaces the yaml value that names `clean_file` by `new_file`.
inline void point_yaml_at(std::vector<std::string>* yaml, const std::string& clean_file, const std::string& new_file) {
  for (std::string& l : *yaml)
    if (const std::size_t p = l.find(clean_file); p != std::string::npos) l.replace(p, clean_file.size(), new_file);
}

/// A CSV with header `t,...` rewritten row by row: `keep` may edit the row's
/// fields and returns false to drop it. Relative `file` fields (frames.csv)
/// are made absolute against `rel_dir` when it is not empty.
inline void edit_timed_csv(const std::string& in, const std::string& out, const std::string& rel_dir,
                           const std::function<bool(double* t_s)>& keep) {
  std::vector<std::string> lines = read_lines(in), kept;
  kept.push_back(lines.at(0));
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<std::string> w = split_csv(lines[k]);
    double t = std::strtod(w.at(0).c_str(), nullptr);
    if (!keep(&t)) continue;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", t);
    w[0] = buf;
    if (!rel_dir.empty() && w.size() > 1 && w[1][0] != '/') w[1] = rel_dir + "/" + w[1];
    std::string row = w[0];
    for (std::size_t i = 1; i < w.size(); ++i) row += "," + w[i];
    kept.push_back(row);
  }
  write_lines(out, kept);
}

/// sats.csv: (t rounded to ms, sat) -> class.
inline std::map<std::pair<long long, std::string>, std::string> read_classes(const std::string& run_dir) {
  std::map<std::pair<long long, std::string>, std::string> out;
  const std::vector<std::string> lines = read_lines(run_dir + "/sats.csv");
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> w = split_csv(lines[k]);
    out[{std::llround(1e3 * std::strtod(w.at(0).c_str(), nullptr)), w.at(1)}] = w.at(5);
  }
  return out;
}

struct EpochRow {
  double t_s = 0.0;
  int n_usable = 0;
  std::string flags;
  bool has(const char* flag) const { return flags.find(flag) != std::string::npos; }
};

inline std::vector<EpochRow> read_epochs(const std::string& run_dir) {
  std::vector<EpochRow> out;
  const std::vector<std::string> lines = read_lines(run_dir + "/epochs.csv");
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> w = split_csv(lines[k]);
    EpochRow r;
    r.t_s = std::strtod(w.at(0).c_str(), nullptr);
    r.n_usable = std::atoi(w.at(2).c_str());
    r.flags = w.size() > 6 ? w[6] : "";
    out.push_back(r);
  }
  return out;
}

}  // namespace skyray::test
