// Text helpers shared by the SVG writers of the report (svg_plot, svg_skyplot,
// svg_top_view): XML escaping and fixed-precision coordinates.
#pragma once
#include <cstdio>
#include <string>

namespace skyray::ports::svg {

inline std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

/// A coordinate or length in px, 0.1 px resolution (what a viewer can show).
inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

/// The opening tag of a document of w x h px on a white background.
inline std::string open_document(int w, int h) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w) + "\" height=\"" +
         std::to_string(h) + "\" font-family=\"sans-serif\" font-size=\"12\">\n" +
         "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

}  // namespace skyray::ports::svg
