// Top view of a drive (ENU, metres, north up, equal scale): the map's occupied
// columns shaded by height, the trajectories (truth as a line, fixes as dots)
// and the reflectors the pipeline used, each joined to the antenna position it
// served. Drawn from the run's map_top.csv and reflectors.csv (map_outputs.hpp).
#pragma once
#include <string>
#include <vector>

namespace skyray::ports {

struct TopViewCell {
  double east_m = 0.0, north_m = 0.0;  ///< cell centre
  double top_m = 0.0;                  ///< top of the column above the antenna's height
};

struct TopViewTrack {
  std::string name;
  std::vector<double> east_m, north_m;
  bool line = false;  ///< a polyline (truth) rather than dots (fixes)
  double dot_px = 1.3;  ///< radius of the dots
};

struct TopViewReflector {
  double east_m = 0.0, north_m = 0.0;          ///< reflection point
  double ant_east_m = 0.0, ant_north_m = 0.0;  ///< antenna at that epoch
  bool extended_wall = false;                  ///< on a wall extended into unobserved space (map (d))
  bool used = true;                            ///< false: a check refused the correction (de-weighted instead)
};

struct TopViewSpec {
  std::string title;
  double cell_m = 2.0;  ///< size of the squares the cells are drawn as
  int width_px = 1000;
  /// A fixed extent (ENU, m) instead of the one the inputs span; everything is clipped to it.
  bool has_box = false;
  double east0_m = 0.0, east1_m = 0.0, north0_m = 0.0, north1_m = 0.0;
};

/// The extent is spec's box, or that of the cells, reflectors and the first
/// track (truth) plus a margin; the other tracks are clipped to it. Non-finite
/// entries are skipped.
std::string svg_top_view(const TopViewSpec& spec, const std::vector<TopViewCell>& cells,
                         const std::vector<TopViewTrack>& tracks, const std::vector<TopViewReflector>& reflectors);

}  // namespace skyray::ports
