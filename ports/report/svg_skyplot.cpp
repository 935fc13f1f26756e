#include "ports/report/svg_skyplot.hpp"

#include <cmath>

#include "ports/report/svg_text.hpp"

namespace skyray::ports {
namespace {

using svg::esc;
using svg::num;

struct ClassStyle {
  const char* cls;
  const char* fill;
  const char* label;
};

// The classes a satellite above the mask can have (sats.csv), in legend order.
const ClassStyle kStyles[] = {
    {"LOS", "#2ca02c", "LOS"},
    {"LOS_DEFAULT", "#bcbd22", "LOS by default (above what the map sees)"},
    {"NLOS_CORRECTED", "#1f77b4", "NLOS, corrected"},
    {"NLOS_DEWEIGHTED", "#d62728", "NLOS, de-weighted"},
};

const char* fill_of(const std::string& cls) {
  for (const ClassStyle& s : kStyles)
    if (cls == s.cls) return s.fill;
  return nullptr;  // below the mask, no ephemeris: not drawn
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kLegendLine_px = 17.0;

}  // namespace

std::string svg_skyplot(const std::string& title, const std::vector<SkyplotPanel>& panels) {
  const int per_row = 4, cell = 300, title_h = 30;
  const int legend_h = static_cast<int>((sizeof kStyles / sizeof kStyles[0] + 1) * kLegendLine_px) + 10;
  const int n = static_cast<int>(panels.size());
  const int cols = n < per_row ? (n > 0 ? n : 1) : per_row;
  const int rows = (n + per_row - 1) / per_row > 0 ? (n + per_row - 1) / per_row : 1;
  const int w = cols * cell, h = title_h + rows * (cell + 20) + legend_h;
  std::string o = svg::open_document(w, h);
  o += "<text x=\"" + num(w / 2.0) + "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" + esc(title) + "</text>\n";
  const double radius = 0.5 * cell - 30;
  for (int p = 0; p < n; ++p) {
    const SkyplotPanel& panel = panels[static_cast<std::size_t>(p)];
    const double cx = (p % per_row) * cell + 0.5 * cell;
    const double cy = title_h + (p / per_row) * (cell + 20) + 20 + 0.5 * cell;
    o += "<text x=\"" + num(cx) + "\" y=\"" + num(cy - radius - 22) + "\" text-anchor=\"middle\">" +
         esc(panel.title) + "</text>\n";
    // Elevation rings every 30 deg (the horizon outermost) and the N/E/S/W axes.
    for (int el = 0; el < 90; el += 30) {
      o += "<circle cx=\"" + num(cx) + "\" cy=\"" + num(cy) + "\" r=\"" + num(radius * (90 - el) / 90.0) +
           "\" fill=\"none\" stroke=\"" + (el == 0 ? "black" : "#ccc") + "\"/>\n";
      if (el > 0)
        o += "<text x=\"" + num(cx + 3) + "\" y=\"" + num(cy - radius * (90 - el) / 90.0 + 12) +
             "\" font-size=\"9\" fill=\"#888\">" + std::to_string(el) + "</text>\n";
    }
    o += "<line x1=\"" + num(cx - radius) + "\" x2=\"" + num(cx + radius) + "\" y1=\"" + num(cy) + "\" y2=\"" + num(cy) +
         "\" stroke=\"#ccc\"/>\n";
    o += "<line x1=\"" + num(cx) + "\" x2=\"" + num(cx) + "\" y1=\"" + num(cy - radius) + "\" y2=\"" + num(cy + radius) +
         "\" stroke=\"#ccc\"/>\n";
    const char* compass[] = {"N", "E", "S", "W"};
    for (int k = 0; k < 4; ++k) {
      const double a = k * 0.5 * kPi;
      o += "<text x=\"" + num(cx + (radius + 10) * std::sin(a)) + "\" y=\"" + num(cy - (radius + 10) * std::cos(a) + 4) +
           "\" text-anchor=\"middle\">" + compass[k] + "</text>\n";
    }
    for (const SkyplotSat& s : panel.sats) {
      const char* fill = fill_of(s.cls);
      if (fill == nullptr || !std::isfinite(s.az_deg) || !std::isfinite(s.el_deg) || s.el_deg < 0.0 || s.el_deg > 90.0)
        continue;
      const double r = radius * (90.0 - s.el_deg) / 90.0, a = s.az_deg * kPi / 180.0;
      const double x = cx + r * std::sin(a), y = cy - r * std::cos(a);
      o += "<circle class=\"sat\" cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"7\" fill=\"" + fill + "\"" +
           (s.truth_nlos == 1 ? " stroke=\"black\" stroke-width=\"2.5\"" : "") + "/>\n";
      o += "<text x=\"" + num(x + 9) + "\" y=\"" + num(y + 4) + "\" font-size=\"10\">" + esc(s.name) + "</text>\n";
    }
  }
  // Legend, one entry per line (a single panel is only 300 px wide): the classes, and the truth ring.
  double ly = h - legend_h + 8;
  for (const ClassStyle& s : kStyles) {
    o += "<circle cx=\"15\" cy=\"" + num(ly) + "\" r=\"6\" fill=\"" + s.fill + "\"/>\n";
    o += "<text x=\"25\" y=\"" + num(ly + 4) + "\">" + esc(s.label) + "</text>\n";
    ly += kLegendLine_px;
  }
  o += "<circle cx=\"15\" cy=\"" + num(ly) + "\" r=\"6\" fill=\"white\" stroke=\"black\" stroke-width=\"2.5\"/>\n";
  o += "<text x=\"25\" y=\"" + num(ly + 4) + "\">ringed: NLOS by the truth labels</text>\n";
  o += "</svg>\n";
  return o;
}

}  // namespace skyray::ports
