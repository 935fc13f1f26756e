#include "ports/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ports/report/svg_text.hpp"

namespace skyray::ports {
namespace {

using svg::esc;
using svg::num;

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string tick(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

PlotSeries cdf_series(const std::string& name, std::vector<double> values) {
  PlotSeries s;
  s.name = name;
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  std::sort(values.begin(), values.end());
  for (std::size_t i = 0; i < values.size(); ++i) {
    s.x.push_back(values[i]);
    s.y.push_back(static_cast<double>(i + 1) / static_cast<double>(values.size()));
  }
  return s;
}

std::string svg_line_plot(const PlotSpec& spec, const std::vector<PlotSeries>& series) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = 0.0, y1 = -INFINITY;
  for (const PlotSeries& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!(x1 > x0)) x1 = x0 + 1.0;
  if (!std::isfinite(x0)) x0 = 0.0, x1 = 1.0;
  if (!(y1 > y0)) y1 = y0 + 1.0;
  const double ml = 60, mr = 150, mt = 30, mb = 45;
  const double w = spec.width_px, h = spec.height_px, pw = w - ml - mr, ph = h - mt - mb;
  auto px = [&](double x) { return ml + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return mt + ph - (y - y0) / (y1 - y0) * ph; };
  std::string o = svg::open_document(spec.width_px, spec.height_px);
  o += "<text x=\"" + num(w / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">" + esc(spec.title) + "</text>\n";
  o += "<rect x=\"" + num(ml) + "\" y=\"" + num(mt) + "\" width=\"" + num(pw) + "\" height=\"" + num(ph) +
       "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int k = 0; k <= 5; ++k) {
    const double xv = x0 + (x1 - x0) * k / 5.0, yv = y0 + (y1 - y0) * k / 5.0;
    o += "<text x=\"" + num(px(xv)) + "\" y=\"" + num(mt + ph + 15) + "\" text-anchor=\"middle\">" + tick(xv) + "</text>\n";
    o += "<text x=\"" + num(ml - 5) + "\" y=\"" + num(py(yv) + 4) + "\" text-anchor=\"end\">" + tick(yv) + "</text>\n";
    o += "<line x1=\"" + num(ml) + "\" x2=\"" + num(ml + pw) + "\" y1=\"" + num(py(yv)) + "\" y2=\"" + num(py(yv)) +
         "\" stroke=\"#ddd\"/>\n";
  }
  o += "<text x=\"" + num(ml + pw / 2) + "\" y=\"" + num(h - 8) + "\" text-anchor=\"middle\">" + esc(spec.x_label) + "</text>\n";
  o += "<text x=\"14\" y=\"" + num(mt + ph / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 14 " +
       num(mt + ph / 2) + ")\">" + esc(spec.y_label) + "</text>\n";
  int c = 0;
  for (const PlotSeries& s : series) {
    std::string pts;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts += num(px(s.x[i])) + "," + num(py(s.y[i])) + " ";
    if (pts.empty()) continue;
    const char* col = kColours[c % 6];
    o += std::string("<polyline fill=\"none\" stroke=\"") + col + "\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
    const double ly = mt + 15 + 18 * c;
    o += "<line x1=\"" + num(ml + pw + 10) + "\" x2=\"" + num(ml + pw + 30) + "\" y1=\"" + num(ly) + "\" y2=\"" +
         num(ly) + "\" stroke=\"" + col + "\" stroke-width=\"2\"/>\n";
    o += "<text x=\"" + num(ml + pw + 35) + "\" y=\"" + num(ly + 4) + "\">" + esc(s.name) + "</text>\n";
    ++c;
  }
  o += "</svg>\n";
  return o;
}

}  // namespace skyray::ports
