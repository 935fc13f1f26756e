// skyray eval: a run folder scored against the dataset's truth (docs/cli.md;
// library: ports/report/eval_report.hpp).
#ifdef SKYRAY_HAVE_PIPELINE  // host builds with yaml-cpp (ports/lidar_io, ports/report)
#include <cmath>
#include <cstdio>
#include <string>

#include "ports/cli/command_registry.hpp"
#include "ports/common/fixed_fields.hpp"
#include "ports/report/eval_figures.hpp"
#include "ports/report/eval_report.hpp"

namespace skyray::cli {

int run_eval(int argc, char** argv) {
  std::string dataset, run, out;
  ports::FigureOptions fig;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--skyplot-t" && i + 1 < argc) {
      for (const std::string& f : ports::split_csv(argv[++i])) {
        double t = 0;
        if (!ports::parse_real(f, &t) || ports::is_blank(f) || !std::isfinite(t)) {
          std::fprintf(stderr, "skyray eval: --skyplot-t: '%s' is not a GPST time in seconds\n", f.c_str());
          return 2;
        }
        fig.skyplot_t_s.push_back(t);
      }
    }
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "skyray eval: unknown option or missing value: %s\n", a.c_str());
      return 2;
    } else if (dataset.empty()) dataset = a;
    else if (run.empty()) run = a;
    else {
      std::fprintf(stderr, "skyray eval: too many arguments\n");
      return 2;
    }
  }
  if (dataset.empty() || run.empty() || out.empty()) {
    std::fprintf(stderr, "usage: skyray eval <dataset-dir> <run-dir> [--skyplot-t t1,t2,...] --out <report-dir>\n");
    return 2;
  }
  ports::EvalResult r;
  std::string err;
  ports::FigureSummary figs;
  if (!ports::evaluate_run(dataset, run, &r, &err) || !ports::write_report(r, out, &err) ||
      !ports::write_figures(dataset, run, out, fig, &figs, &err)) {
    std::fprintf(stderr, "skyray eval: %s\n", err.c_str());
    return 2;
  }
  for (const auto& m : r.methods)
    std::printf("%-7s mean %.2f m  std %.2f m  max %.2f m  availability %.1f %%\n", m.method.c_str(), m.mean_m, m.std_m,
                m.max_m, 100.0 * m.availability);
  for (const auto& b : r.bins)
    std::printf("el %2.0f-%2.0f: detection %.1f %% (%lld/%lld)  false alarm %.1f %% (%lld/%lld)\n", b.lo_deg, b.hi_deg,
                100.0 * b.detection_rate(), b.detected, b.true_nlos, 100.0 * b.false_alarm_rate(), b.false_alarms,
                b.true_los);
  std::printf("figures: skyplot of %zu epochs, top view with %lld reflectors and %lld map cells\n",
              figs.skyplot_t_s.size(), figs.reflectors, figs.map_cells);
  std::printf("delay: %lld pairs, median error %.2f m, median |error| %.2f m\n", r.delay_pairs, r.delay_err_median_m,
              r.delay_abs_err_median_m);
  return 0;
}

SKYRAY_REGISTER_COMMAND("eval", "eval <dataset-dir> <run-dir> [--skyplot-t t1,t2,...] --out <report-dir>", run_eval);

}  // namespace skyray::cli
#endif
