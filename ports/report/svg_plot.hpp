// Plain-SVG line charts (no dependencies): several named series on shared
// axes, with ticks and a legend. Used for the 2D error over time and its CDF.
#pragma once
#include <string>
#include <vector>

namespace skyray::ports {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  int width_px = 800, height_px = 400;
};

/// SVG document text; empty series are skipped, non-finite points dropped.
std::string svg_line_plot(const PlotSpec& spec, const std::vector<PlotSeries>& series);
/// Empirical CDF of values as a series (x sorted, y in (0, 1]).
PlotSeries cdf_series(const std::string& name, std::vector<double> values);

}  // namespace skyray::ports
