// Skyplots of chosen epochs (the paper's Fig. 9-style view): each satellite at
// its azimuth/elevation, coloured by the class the pipeline gave it (LOS,
// LOS by default, NLOS corrected, NLOS de-weighted), ringed in black where the
// truth labels call it NLOS. Several epochs side by side in one SVG.
#pragma once
#include <string>
#include <vector>

namespace skyray::ports {

struct SkyplotSat {
  std::string name;     ///< RINEX 3 id, e.g. "C13"
  double az_deg = 0.0;  ///< azimuth from north, clockwise
  double el_deg = 0.0;
  std::string cls;      ///< sats.csv class name
  int truth_nlos = -1;  ///< 1 NLOS, 0 LOS, -1 no label
};

struct SkyplotPanel {
  std::string title;
  std::vector<SkyplotSat> sats;
};

/// Up to 4 panels per row; non-finite or out-of-range angles are not drawn.
std::string svg_skyplot(const std::string& title, const std::vector<SkyplotPanel>& panels);

}  // namespace skyray::ports
