// The report's map figures (issue 5, paper Fig. 9-11 style), from a run folder:
//  - skyplot.svg: chosen epochs' satellites by class (sats.csv), ringed where
//    the truth labels (nlos.csv) call them NLOS;
//  - topview.svg: the map's columns (map_top.csv), the truth trajectory, the
//    WLS and CR-WLS fixes, and the reflectors the pipeline found (reflectors.csv),
//    all in ENU about the truth's first point; the run's map offsets are
//    anchored on the truth position of their epoch;
//  - topview_epoch.svg: one epoch up close (160 x 120 m around the antenna):
//    the window's snapshot nearest to it, that epoch's reflectors, its fixes.
// Runs written before map_top.csv / reflectors.csv existed still get a top view
// (tracks only). Every input row is checked; a malformed one is an error naming
// the file, the line and the field.
#pragma once
#include <string>
#include <vector>

namespace skyray::ports {

struct FigureOptions {
  /// Epochs for the skyplot (GPST seconds, matched within 0.5 s); empty: chosen
  /// automatically (the epoch with the most corrected satellites, the one with
  /// the most de-weighted, and those at a third and two thirds of the run).
  std::vector<double> skyplot_t_s;
};

struct FigureSummary {
  std::vector<double> skyplot_t_s;  ///< the epochs drawn
  long long reflectors = 0;         ///< reflectors drawn
  long long map_cells = 0;          ///< map_top.csv rows anchored on the truth
  double focus_t_s = 0.0;           ///< the epoch of topview_epoch.svg (the first skyplot epoch chosen)
  bool skyplot = false, top_view = false, focus_view = false;
};

bool write_figures(const std::string& dataset_dir, const std::string& run_dir, const std::string& report_dir,
                   const FigureOptions& opt, FigureSummary* summary, std::string* err);

}  // namespace skyray::ports
