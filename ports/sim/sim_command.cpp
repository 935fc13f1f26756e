// Argument parsing for `skyray sim` (docs/cli.md).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ports/sim/sim_runner.hpp"

namespace skyray::sim {
namespace {

bool parse_u64(const char* s, std::uint64_t* out) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (end == s || *end != '\0') return false;
  *out = v;
  return true;
}
bool parse_double(const char* s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0') return false;
  *out = v;
  return true;
}

void usage() {
  std::fprintf(stderr,
               "usage: skyray sim <open|medium|deep|bus> [--seed N] [--duration-s S] [--lidar HDL-32E|VLP-16]\n"
               "                  [--pcap] [--ubx] [--xsens] [--no-lidar] [--no-gnss] [--no-noise] [--gnss-epoch 2020|2019]\n"
               "                  [--cn0-model clean|urban] [--shared-data DIR] [--threads N] [--stops N] --out <dataset-dir>\n");
}

}  // namespace

int run_sim_command(int argc, char** argv) {
  if (argc < 2) {
    usage();
    return 2;
  }
  SimOptions opt;
  opt.preset = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char** v) {
      if (i + 1 >= argc) return false;
      *v = argv[++i];
      return true;
    };
    const char* v = nullptr;
    bool ok = true;
    if (a == "--seed") ok = value(&v) && parse_u64(v, &opt.seed);
    else if (a == "--duration-s") ok = value(&v) && parse_double(v, &opt.duration_s);
    else if (a == "--out") ok = value(&v) && (opt.out_dir = v, true);
    else if (a == "--lidar") ok = value(&v) && (opt.lidar_model = v, true);
    else if (a == "--gnss-epoch") ok = value(&v) && (opt.gnss_epoch = v, true);
    else if (a == "--shared-data") ok = value(&v) && (opt.shared_data_dir = v, true);
    else if (a == "--threads") {
      std::uint64_t n = 0;
      ok = value(&v) && parse_u64(v, &n) && n >= 1 && n <= 64;
      opt.threads = static_cast<int>(n);
    } else if (a == "--stops") {
      std::uint64_t n = 0;
      ok = value(&v) && parse_u64(v, &n) && n <= 100;
      opt.stops = static_cast<int>(n);
    } else if (a == "--pcap") opt.pcap = true;
    else if (a == "--ubx") opt.ubx = true;
    else if (a == "--xsens") opt.xsens = true;
    else if (a == "--no-lidar") opt.lidar = false;
    else if (a == "--no-gnss") opt.gnss = false;
    else if (a == "--no-noise") opt.noise = false;
    else if (a == "--cn0-model") ok = value(&v) && (v == std::string("clean") || v == std::string("urban")) && (opt.cn0_model = v, true);
    else {
      std::fprintf(stderr, "skyray sim: unknown option '%s'\n", a.c_str());
      usage();
      return 2;
    }
    if (!ok) {
      std::fprintf(stderr, "skyray sim: bad or missing value for '%s'\n", a.c_str());
      return 2;
    }
  }
  if (opt.out_dir.empty()) {
    std::fprintf(stderr, "skyray sim: --out <dataset-dir> is required\n");
    return 2;
  }
  SimSummary summary;
  std::string err;
  if (!run_sim(opt, &summary, &err)) {
    std::fprintf(stderr, "skyray sim: %s\n", err.c_str());
    return 2;
  }
  std::printf("%s", format_summary(summary).c_str());
  return 0;
}

}  // namespace skyray::sim
