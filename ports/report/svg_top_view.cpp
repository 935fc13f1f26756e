#include "ports/report/svg_top_view.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "ports/report/svg_text.hpp"

namespace skyray::ports {
namespace {

using svg::esc;
using svg::num;

const char* kTrackColours[] = {"black", "#d62728", "#1f77b4", "#ff7f0e", "#2ca02c"};

/// Column tops binned for shading: the ground clutter a car or kerb leaves, a
/// low wall, what the top beam reaches, and above.
struct HeightShade {
  double below_m;
  const char* fill;
  const char* label;
};
const HeightShade kShades[] = {
    {3.0, "#e4e4e4", "top < 3 m above the antenna"},
    {10.0, "#bdbdbd", "3-10 m"},
    {20.0, "#8c8c8c", "10-20 m"},
    {1e300, "#555555", "> 20 m"},
};

int shade_of(double top_m) {
  int i = 0;
  while (i + 1 < static_cast<int>(sizeof kShades / sizeof kShades[0]) && top_m >= kShades[i].below_m) ++i;
  return i;
}

struct Box {
  double e0 = INFINITY, e1 = -INFINITY, n0 = INFINITY, n1 = -INFINITY;
  void add(double e, double n) {
    if (!std::isfinite(e) || !std::isfinite(n)) return;
    e0 = std::min(e0, e), e1 = std::max(e1, e), n0 = std::min(n0, n), n1 = std::max(n1, n);
  }
  bool empty() const { return !(e1 >= e0 && n1 >= n0); }
};

}  // namespace

std::string svg_top_view(const TopViewSpec& spec, const std::vector<TopViewCell>& cells,
                         const std::vector<TopViewTrack>& tracks, const std::vector<TopViewReflector>& reflectors) {
  Box box;
  for (const TopViewCell& c : cells) box.add(c.east_m, c.north_m);
  for (const TopViewReflector& r : reflectors) box.add(r.east_m, r.north_m), box.add(r.ant_east_m, r.ant_north_m);
  if (!tracks.empty())
    for (std::size_t i = 0; i < tracks[0].east_m.size() && i < tracks[0].north_m.size(); ++i)
      box.add(tracks[0].east_m[i], tracks[0].north_m[i]);
  if (box.empty()) box = Box{-50.0, 50.0, -50.0, 50.0};
  const double margin_m = 20.0;
  box.e0 -= margin_m, box.e1 += margin_m, box.n0 -= margin_m, box.n1 += margin_m;
  if (spec.has_box && spec.east1_m > spec.east0_m && spec.north1_m > spec.north0_m)
    box = Box{spec.east0_m, spec.east1_m, spec.north0_m, spec.north1_m};
  const double ml = 60, mr = 20, mt = 30, legend_h = 110;
  const double pw = spec.width_px - ml - mr;
  const double scale = pw / (box.e1 - box.e0);  // px per metre, both axes
  // A long east-west drive would give a sliver: at least 200 px of plot height,
  // growing the northing range instead of squashing the scale.
  double ph = (box.n1 - box.n0) * scale;
  if (ph < 200.0) {
    const double grow_m = (200.0 / scale - (box.n1 - box.n0)) / 2.0;
    box.n0 -= grow_m, box.n1 += grow_m, ph = 200.0;
  }
  const int h = static_cast<int>(std::ceil(mt + ph + 40 + legend_h));
  auto px = [&](double e) { return ml + (e - box.e0) * scale; };
  auto py = [&](double n) { return mt + (box.n1 - n) * scale; };
  std::string o = svg::open_document(spec.width_px, h);
  o += "<text x=\"" + num(spec.width_px / 2.0) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">" + esc(spec.title) +
       "</text>\n";
  o += "<defs><clipPath id=\"plot\"><rect x=\"" + num(ml) + "\" y=\"" + num(mt) + "\" width=\"" + num(pw) +
       "\" height=\"" + num(ph) + "\"/></clipPath></defs>\n";
  o += "<rect x=\"" + num(ml) + "\" y=\"" + num(mt) + "\" width=\"" + num(pw) + "\" height=\"" + num(ph) +
       "\" fill=\"none\" stroke=\"black\"/>\n<g clip-path=\"url(#plot)\">\n";
  // Cells: binned to cell_m squares (the highest top wins), then each row's
  // runs of one shade merged into one rectangle (a 1.5 km drive has ~10^4 cells).
  const double c_m = spec.cell_m > 0.0 ? spec.cell_m : 2.0;
  std::map<std::pair<long long, long long>, double> top;  // (row from north, column) -> top
  for (const TopViewCell& c : cells) {
    if (!std::isfinite(c.east_m) || !std::isfinite(c.north_m) || !std::isfinite(c.top_m)) continue;
    const std::pair<long long, long long> k{static_cast<long long>(std::floor((box.n1 - c.north_m) / c_m)),
                                            static_cast<long long>(std::floor((c.east_m - box.e0) / c_m))};
    const auto it = top.find(k);
    if (it == top.end()) top.emplace(k, c.top_m);
    else it->second = std::max(it->second, c.top_m);
  }
  // One path per shade (a rectangle as "M x y h w v h h -w z": a third of the
  // bytes of <rect> elements; the deep drive's view was 860 kB with those).
  constexpr int kNumShades = static_cast<int>(sizeof kShades / sizeof kShades[0]);
  std::string paths[kNumShades];
  const std::string cell_h = num(c_m * scale);
  for (auto it = top.begin(); it != top.end();) {
    const long long row = it->first.first, col0 = it->first.second;
    const int shade = shade_of(it->second);
    long long col1 = col0;
    auto next = std::next(it);
    while (next != top.end() && next->first.first == row && next->first.second == col1 + 1 &&
           shade_of(next->second) == shade) {
      col1 = next->first.second;
      ++next;
    }
    const auto d = [](long long i) { return static_cast<double>(i); };
    const std::string w = num(d(col1 - col0 + 1) * c_m * scale);
    paths[shade] += "M" + num(px(box.e0 + d(col0) * c_m)) + " " + num(py(box.n1 - d(row) * c_m)) + "h" + w + "v" +
                    cell_h + "h-" + w + "z";
    it = next;
  }
  for (int k = 0; k < kNumShades; ++k)
    if (!paths[k].empty()) o += std::string("<path class=\"cells\" fill=\"") + kShades[k].fill + "\" d=\"" + paths[k] + "\"/>\n";
  // Reflectors: a faint line from the antenna, a dot on the reflector.
  for (const TopViewReflector& r : reflectors) {
    if (!std::isfinite(r.east_m) || !std::isfinite(r.north_m) || !std::isfinite(r.ant_east_m) ||
        !std::isfinite(r.ant_north_m))
      continue;
    const char* col = r.extended_wall ? "#9467bd" : "#1f77b4";
    o += "<line x1=\"" + num(px(r.ant_east_m)) + "\" y1=\"" + num(py(r.ant_north_m)) + "\" x2=\"" + num(px(r.east_m)) +
         "\" y2=\"" + num(py(r.north_m)) + "\" stroke=\"" + col + "\" stroke-opacity=\"0.35\" stroke-width=\"0.8\"/>\n";
    o += std::string("<circle class=\"reflector\" cx=\"") + num(px(r.east_m)) + "\" cy=\"" + num(py(r.north_m)) +
         "\" r=\"3\" " + (r.used ? std::string("fill=\"") + col + "\"" : std::string("fill=\"white\" stroke=\"") + col + "\"") +
         "/>\n";
  }
  // Tracks last, so the trajectory stays visible over the map.
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    const TopViewTrack& tr = tracks[t];
    const char* col = kTrackColours[t % (sizeof kTrackColours / sizeof kTrackColours[0])];
    std::string pts;
    for (std::size_t i = 0; i < tr.east_m.size() && i < tr.north_m.size(); ++i) {
      if (!std::isfinite(tr.east_m[i]) || !std::isfinite(tr.north_m[i])) continue;
      if (tr.line) pts += num(px(tr.east_m[i])) + "," + num(py(tr.north_m[i])) + " ";
      else
        o += "<circle cx=\"" + num(px(tr.east_m[i])) + "\" cy=\"" + num(py(tr.north_m[i])) + "\" r=\"" + num(tr.dot_px) +
             "\" fill=\"" + col + "\" fill-opacity=\"0.6\"/>\n";
    }
    if (tr.line && !pts.empty())
      o += std::string("<polyline fill=\"none\" stroke=\"") + col + "\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
  }
  o += "</g>\n";
  // Scale bar: a round length near a fifth of the width.
  const double target_m = 0.2 * (box.e1 - box.e0);
  double bar_m = std::pow(10.0, std::floor(std::log10(target_m)));
  if (bar_m * 5 <= target_m) bar_m *= 5;
  else if (bar_m * 2 <= target_m) bar_m *= 2;
  const double by = mt + ph + 20;
  o += "<line x1=\"" + num(ml) + "\" x2=\"" + num(ml + bar_m * scale) + "\" y1=\"" + num(by) + "\" y2=\"" + num(by) +
       "\" stroke=\"black\" stroke-width=\"3\"/>\n";
  char b[64];
  std::snprintf(b, sizeof b, "%g m (north up)", bar_m);
  o += "<text x=\"" + num(ml + bar_m * scale + 8) + "\" y=\"" + num(by + 4) + "\">" + b + "</text>\n";
  // Legend: shades, reflectors, tracks.
  double ly = by + 25;
  for (const HeightShade& s : kShades) {
    o += "<rect x=\"" + num(ml) + "\" y=\"" + num(ly - 8) + "\" width=\"12\" height=\"12\" fill=\"" + s.fill + "\"/>\n";
    o += "<text x=\"" + num(ml + 18) + "\" y=\"" + num(ly + 3) + "\">map: " + esc(s.label) + "</text>\n";
    ly += 17;
  }
  double lx = ml + 300;
  ly = by + 25;
  const char* refl_label[] = {"reflector on a face the LiDAR saw", "reflector on a wall extended upward (map (d))",
                              "hollow: correction refused, de-weighted"};
  const char* refl_col[] = {"#1f77b4", "#9467bd", "#1f77b4"};
  for (int k = 0; k < 3; ++k) {
    o += "<circle cx=\"" + num(lx + 6) + "\" cy=\"" + num(ly - 2) + "\" r=\"4\" " +
         (k < 2 ? std::string("fill=\"") + refl_col[k] + "\"" : std::string("fill=\"white\" stroke=\"") + refl_col[k] + "\"") +
         "/>\n<text x=\"" + num(lx + 18) + "\" y=\"" + num(ly + 3) + "\">" + refl_label[k] + "</text>\n";
    ly += 17;
  }
  lx = ml + 640;
  ly = by + 25;
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    const char* col = kTrackColours[t % (sizeof kTrackColours / sizeof kTrackColours[0])];
    if (tracks[t].line)
      o += "<line x1=\"" + num(lx) + "\" x2=\"" + num(lx + 14) + "\" y1=\"" + num(ly - 2) + "\" y2=\"" + num(ly - 2) +
           "\" stroke=\"" + col + "\" stroke-width=\"2\"/>\n";
    else
      o += "<circle cx=\"" + num(lx + 7) + "\" cy=\"" + num(ly - 2) + "\" r=\"4\" fill=\"" + col + "\" fill-opacity=\"0.6\"/>\n";
    o += "<text x=\"" + num(lx + 20) + "\" y=\"" + num(ly + 3) + "\">" + esc(tracks[t].name) + "</text>\n";
    ly += 17;
  }
  o += "</svg>\n";
  return o;
}

}  // namespace skyray::ports
