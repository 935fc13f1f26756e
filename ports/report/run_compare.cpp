#include "ports/report/run_compare.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "ports/report/eval_report.hpp"

namespace skyray::ports {
namespace {

using Key = std::pair<long long, std::string>;  // (t in ms, sat)

bool read_classes(const std::string& run, std::map<Key, std::string>* out, std::string* err) {
  const std::string path = run + "/sats.csv";
  std::ifstream f(path);
  if (!f) {
    *err = path + ": cannot open";
    return false;
  }
  std::string line;
  std::getline(f, line);  // header t,sat,az_deg,el_deg,cn0_dbhz,class,delay_m,weight
  while (std::getline(f, line)) {
    std::istringstream is(line);
    std::string t, sat, az, el, cn0, cls;
    if (!std::getline(is, t, ',') || !std::getline(is, sat, ',') || !std::getline(is, az, ',') ||
        !std::getline(is, el, ',') || !std::getline(is, cn0, ',') || !std::getline(is, cls, ',')) {
      *err = path + ": short row: " + line;
      return false;
    }
    if (cls == "LOS_DEFAULT") cls = "LOS";
    (*out)[Key(std::llround(std::stod(t) * 1000.0), sat)] = cls;
  }
  return true;
}

bool classified(const std::string& c) { return c != "BELOW_MASK" && c != "NO_EPHEMERIS"; }
bool is_nlos_class(const std::string& c) { return c.rfind("NLOS", 0) == 0; }

}  // namespace

bool compare_sat_classes(const std::string& run_a, const std::string& run_b, ClassAgreement* out, std::string* err) {
  *out = ClassAgreement();
  std::map<Key, std::string> a, b;
  if (!read_classes(run_a, &a, err) || !read_classes(run_b, &b, err)) return false;
  for (const auto& [k, ca] : a) {
    const auto it = b.find(k);
    if (it == b.end()) {
      ++out->only_in_one;
      continue;
    }
    const std::string& cb = it->second;
    if (!classified(ca) && !classified(cb)) continue;
    ++out->compared;
    out->same_class += ca == cb;
    out->same_los_nlos += is_nlos_class(ca) == is_nlos_class(cb) && classified(ca) == classified(cb);
  }
  for (const auto& kv : b)
    if (a.find(kv.first) == a.end()) ++out->only_in_one;
  return true;
}

int run_compare_runs(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: skyray_compare_runs <dataset-dir> <run-a> <run-b>\n");
    return 2;
  }
  ClassAgreement ag;
  std::string err;
  EvalResult ea, eb;
  if (!compare_sat_classes(argv[2], argv[3], &ag, &err) || !evaluate_run(argv[1], argv[2], &ea, &err) ||
      !evaluate_run(argv[1], argv[3], &eb, &err)) {
    std::fprintf(stderr, "skyray_compare_runs: %s\n", err.c_str());
    return 2;
  }
  std::printf("satellite-epochs compared %lld, same class %.2f %%, same LOS/NLOS %.2f %%, in one run only %lld\n",
              ag.compared, 100.0 * ag.class_share(), 100.0 * ag.los_nlos_share(), ag.only_in_one);
  for (const MethodScore& ma : ea.methods)
    for (const MethodScore& mb : eb.methods)
      if (ma.method == mb.method)
        std::printf("%-7s mean 2D  a %.3f m  b %.3f m  b/a %.4f  (solved %d / %d)\n", ma.method.c_str(), ma.mean_m,
                    mb.mean_m, ma.mean_m > 0 ? mb.mean_m / ma.mean_m : 0.0, ma.solved, mb.solved);
  return 0;
}

}  // namespace skyray::ports
